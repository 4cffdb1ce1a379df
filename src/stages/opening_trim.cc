// Closed doors flush with the wall, seen by their trim. A flush leaf is wall
// to every other rule (no gap, no ray through, no offset), but real doors and
// the IFC models' door linings stand 1-4 cm proud of the face around it.
#include <algorithm>
#include <cmath>
#include <utility>

#include "internal/openings_trim.h"
#include "scan2bim/core/math.h"

namespace scan2bim::stages::internal {
namespace {

// A jamb column is trim in this share of its known cells up to its top ...
constexpr double kJambShare = 0.5;
// ... bridging at most this many non-trim cells in a row ...
constexpr int kJambMaxMiss = 3;
// ... and starts within this many cells of the floor (skirting, floor noise).
constexpr int kJambFootCells = 3;
// Trim strips are at most this wide (an architrave: 5-10 cm).
constexpr double kMaxJambWidthM = 0.2;
// The panel between the jambs: seen over this share of its cells ...
constexpr double kPanelMinSeen = 0.5;
// ... trim (proud) in less than this share (else a board, a cupboard front,
// or a far wall whose noise stands proud in cells all over: 37% on a Kinect
// sweep's wall 3 m away, 3-13% on the closed leaves of the IFC scenes) ...
constexpr double kPanelMaxProud = 0.2;
// ... and seen through in less than this share (else an open doorway).
constexpr double kPanelMaxThrough = 0.1;
// A head trim row: this share of the panel's columns proud, within this
// many rows below the jambs' top.
constexpr double kHeadShare = 0.4;
constexpr int kHeadSearchCells = 6;

// A leaf standing uniformly proud of the face, no trim (a 1 cm step): a
// laser scan's noise leaves about half of its seen cells proud (1 cm is 3-4
// sigma), and scan lines a cell apart leave every other column unseen. Its
// proud cells join across up to this many unseen cells in a row or column ...
constexpr int kLeafBridgeCells = 2;
// ... are this share of the seen cells of their rectangle ...
constexpr double kLeafMinProud = 0.4;
// ... and the face beside and above it is seen in this share of its cells,
// proud in at most that share.
constexpr double kLeafMinSeenAround = 0.3;
constexpr double kLeafMaxProudAround = 0.15;

// Heights of rows compared as doubles: slack for rounding.
constexpr double kRowSlackM = 1e-6;

// Median absolute deviation to a Gaussian's sigma.
constexpr double kMadToSigma = 1.4826;

// A cell is trim when this share of its points stands proud.
constexpr double kProudShare = 0.4;

struct Jamb {
  int iu0, iu1;  // columns, inclusive
  double top;    // height of the trim's top above the raster floor (m)
  int64_t cells;
};

// Per raster cell: 1 trim (proud of the face), 0 face or recessed, -1 no point.
std::vector<int8_t> ProudCells(const WorkingCloud& cloud, const Plane& w, const WallRaster& r,
                               const std::vector<int32_t>& near_face, const OpeningOptions& o) {
  std::vector<float> all;
  for (int32_t i : w.inliers)
    all.push_back(static_cast<float>(w.Distance(cloud.points[i].cast<double>())));
  std::vector<int8_t> proud(static_cast<size_t>(r.nu) * r.nv, -1);
  if (all.empty()) return proud;
  const double face = NthSmallest(&all, all.size() / 2);
  // Noisy faces (depth cameras) need a trim clearly above their spread: the
  // face's own robust spread (MAD), not the plane's noise_sigma_m, which is
  // its worst tile's (a corner, a column or the trim itself may give 3 cm on
  // a laser-scanned wall of 3 mm noise).
  for (float& x : all) x = std::abs(x - static_cast<float>(face));
  const double spread = kMadToSigma * NthSmallest(&all, all.size() / 2);
  const double lo = std::max(o.door_trim_min_m, 2.0 * spread);
  if (!(lo < o.door_trim_max_m)) return proud;
  std::vector<std::vector<float>> d(proud.size());
  for (const auto* set : {&w.inliers, &w.band, &near_face})
    for (int32_t i : *set) {
      const Eigen::Vector3d p = cloud.points[i].cast<double>();
      int iu, iv;
      if (!r.Cell(r.t.dot(p.head<2>()), p.z(), &iu, &iv)) continue;
      d[r.Index(iu, iv)].push_back(static_cast<float>(w.Distance(p) - face));
    }
  // A share, not the median: a trim narrower than a cell straddles two.
  for (size_t k = 0; k < d.size(); ++k) {
    if (d[k].empty()) continue;
    const auto in = std::count_if(d[k].begin(), d[k].end(),
                                  [&](float x) { return x >= lo && x <= o.door_trim_max_m; });
    proud[k] = in >= kProudShare * d[k].size();
  }
  return proud;
}

// Height (above the raster floor) to which column iu is trim from the floor,
// bridging a few non-trim cells (noise, a hinge), or 0 when it is none.
double ColumnTop(const std::vector<int8_t>& proud, const WallRaster& r, int iu) {
  int known = 0, trim = 0, miss = 0, top = -1, trim_at_top = 0, known_at_top = 0;
  for (int iv = 0; iv < r.nv; ++iv) {
    const int8_t c = proud[r.Index(iu, iv)];
    if (c < 0) continue;
    ++known;
    if (c == 1) {
      if (top < 0 && iv > kJambFootCells) return 0;  // trim starting off the floor
      ++trim;
      top = iv, miss = 0, trim_at_top = trim, known_at_top = known;
    } else if (top >= 0 && ++miss > kJambMaxMiss) {
      break;
    }
  }
  if (top < 0 || trim_at_top < kJambShare * known_at_top) return 0;
  return r.cell * (top + 1);
}

// Jambs: runs of columns trim from the floor to a door's height. A trim about
// a cell wide, sampled by scan lines about a cell apart, falls alternately in
// two columns: each column is tested together with its right neighbour.
std::vector<Jamb> FindJambs(const std::vector<int8_t>& cells, const WallRaster& r,
                            const OpeningOptions& o) {
  std::vector<int8_t> proud(cells.size(), -1);
  for (int iv = 0; iv < r.nv; ++iv)
    for (int iu = 0; iu + 1 < r.nu; ++iu) {
      const int8_t a = cells[r.Index(iu, iv)], b = cells[r.Index(iu + 1, iv)];
      proud[r.Index(iu, iv)] = std::max(a, b);
    }
  std::vector<Jamb> jambs;
  const double lo = o.door_min_height_m - o.door_leaf_height_slack_m;
  const double hi = o.door_max_height_m + r.cell;
  const int max_cols = static_cast<int>(std::floor(kMaxJambWidthM / r.cell));
  for (int iu = 0; iu < r.nu;) {
    const double top = ColumnTop(proud, r, iu);
    if (top < lo || top > hi) {
      ++iu;
      continue;
    }
    Jamb j{iu, iu, top, 0};
    std::vector<double> tops = {top};
    while (j.iu1 + 1 < r.nu) {
      const double t = ColumnTop(proud, r, j.iu1 + 1);
      if (t < lo || t > hi) break;
      ++j.iu1;
      tops.push_back(t);
    }
    iu = j.iu1 + 1;
    j.iu1 = std::min(j.iu1 + 1, r.nu - 1);  // the last pair's right column
    // A wide proud band is no trim. The pairs add a column on either side of
    // the proud ones (a 3-cell lining spans 5 columns here).
    if (j.iu1 - j.iu0 - 1 > max_cols) continue;
    std::sort(tops.begin(), tops.end());
    j.top = tops[tops.size() / 2];
    for (int c = j.iu0; c <= j.iu1; ++c)
      for (int iv = 0; iv < r.nv; ++iv) j.cells += cells[r.Index(c, iv)] == 1;
    jambs.push_back(j);
  }
  return jambs;
}

// The closed door over columns [c0, c1] from the raster floor to height,
// unless its head lies in the ceiling strip.
bool ClosedDoor(const WallRaster& r, const Plane& w, int c0, int c1, double height,
                const OpeningOptions& o, Opening* op) {
  double floor_z, ceiling_z;
  r.StoreyAt(r.floor_z, r.floor_z + height, o.door_floor_contact_m, &floor_z, &ceiling_z);
  // A head in the ceiling strip is the wall-ceiling junction (its noisy
  // pieces stand proud too), not a trim under the ceiling.
  if (r.floor_z + height > ceiling_z - o.opening_border_m + kRowSlackM) return false;
  const double width = r.cell * (c1 - c0 + 1);
  op->cls = PointClass::kDoor;
  op->state = "closed";
  op->host_plane = w.id;
  op->width_m = width;
  op->height_m = height;
  op->bottom_m = r.floor_z - floor_z;
  op->center = r.ToWorld(r.U(c0) + 0.5 * width, r.floor_z + 0.5 * height);
  op->parts = 1;
  return true;
}

// The door between two jambs, if the panel between them is a closed leaf.
bool DoorBetween(const std::vector<int8_t>& proud, const WallRaster& r, const Plane& w,
                 const Jamb& a, const Jamb& b, const OpeningOptions& o, TrimDoor* out) {
  // Trim stands proud of a face that goes on beyond it: a proud column at the
  // face's end is the corner, the other wall seen at grazing incidence.
  if (a.iu0 == 0 || b.iu1 == r.nu - 1) return false;
  const int c0 = a.iu1 + 1, c1 = b.iu0 - 1;
  const double width = r.cell * (c1 - c0 + 1);
  if (c1 < c0 || width < o.door_min_width_m || width > o.door_max_width_m) return false;
  // The jambs' tops may differ (one seen sparsely); the head decides.
  const int top_row = static_cast<int>(std::floor(std::max(a.top, b.top) / r.cell)) - 1;
  int cells = 0, seen = 0, trim = 0, through = 0;
  for (int iv = 0; iv <= top_row; ++iv)
    for (int iu = c0; iu <= c1; ++iu) {
      const int i = r.Index(iu, iv);
      ++cells;
      seen += proud[i] >= 0;
      trim += proud[i] == 1;
      // Seen through where the face showed nothing: a doorway. Rays "through"
      // a leaf seen on the face are virtual viewpoints' lines of sight to its
      // back face (a thin leaf blocks no cell of their occupancy grid).
      through += r.through[i] > 0 && proud[i] < 0;
    }
  if (cells == 0 || seen < kPanelMinSeen * cells || trim >= kPanelMaxProud * seen ||
      through >= kPanelMaxThrough * cells)
    return false;
  // The head trim joins the jambs (two jambs of neighbouring doors have
  // none between them); its lower edge is the doorway's top.
  double height = -1;
  for (int iv = std::max(0, top_row - kHeadSearchCells); iv <= top_row + 1 && iv < r.nv; ++iv) {
    int row = 0;
    for (int iu = c0; iu <= c1; ++iu) row += proud[r.Index(iu, iv)] == 1;
    if (row >= kHeadShare * (c1 - c0 + 1)) {
      height = r.cell * iv;
      break;
    }
  }
  if (height < o.door_min_height_m || height > o.door_max_height_m) return false;
  if (!ClosedDoor(r, w, c0, c1, height, o, &out->opening)) return false;
  out->support = a.cells + b.cells;
  return true;
}

// Components of proud cells, joined across unseen cells (see kLeafBridgeCells).
std::vector<CellRect> ProudComponents(const std::vector<int8_t>& proud, const WallRaster& r) {
  std::vector<CellRect> out;
  std::vector<char> done(proud.size(), 0);
  std::vector<int> stack;
  for (size_t s = 0; s < proud.size(); ++s) {
    if (proud[s] != 1 || done[s]) continue;
    CellRect c{r.nu, -1, r.nv, -1, 0};
    stack = {static_cast<int>(s)};
    done[s] = 1;
    while (!stack.empty()) {
      const int i = stack.back(), iu = i % r.nu, iv = i / r.nu;
      stack.pop_back();
      ++c.support;
      c.iu0 = std::min(c.iu0, iu), c.iu1 = std::max(c.iu1, iu);
      c.iv0 = std::min(c.iv0, iv), c.iv1 = std::max(c.iv1, iv);
      for (int dv = -kLeafBridgeCells - 1; dv <= kLeafBridgeCells + 1; ++dv)
        for (int du = -kLeafBridgeCells - 1; du <= kLeafBridgeCells + 1; ++du) {
          const int ju = iu + du, jv = iv + dv;
          if (ju < 0 || ju >= r.nu || jv < 0 || jv >= r.nv) continue;
          const bool near = std::abs(du) <= 1 && std::abs(dv) <= 1;
          if (!near && du != 0 && dv != 0) continue;  // bridges along a row or column
          const int j = r.Index(ju, jv);
          if (proud[j] != 1 || done[j]) continue;
          bool open = true;  // the cells between are unseen
          for (int k = 1; !near && k < std::abs(du) + std::abs(dv); ++k)
            open =
                open &&
                proud[r.Index(iu + k * (du > 0) - k * (du < 0), iv + k * (dv > 0) - k * (dv < 0))] <
                    0;
          if (open) done[j] = 1, stack.push_back(j);
        }
    }
    out.push_back(c);
  }
  return out;
}

// Proud and seen cells of [u0, u1] x [v0, v1].
void CountProud(const std::vector<int8_t>& proud, const WallRaster& r, int u0, int u1, int v0,
                int v1, int* seen, int* trim) {
  *seen = *trim = 0;
  for (int iv = v0; iv <= v1; ++iv)
    for (int iu = u0; iu <= u1; ++iu) {
      const int8_t c = proud[r.Index(iu, iv)];
      *seen += c >= 0, *trim += c == 1;
    }
}

// Closed leaves standing proud of the face by a trim's depth all over, with
// no trim of their own: door-sized rectangles of proud cells from the floor,
// the flush face seen on their sides and above.
std::vector<TrimDoor> ProudLeaves(const std::vector<int8_t>& proud, const WallRaster& r,
                                  const Plane& w, const OpeningOptions& o) {
  std::vector<TrimDoor> out;
  auto share = [&](int u0, int u1, int v0, int v1) {
    int seen, trim;
    CountProud(proud, r, u0, u1, v0, v1, &seen, &trim);
    return seen > 0 ? static_cast<double>(trim) / seen : 0.0;
  };
  for (CellRect c : ProudComponents(proud, r)) {
    // Its rectangle from the floor; edge columns straddling the face trimmed.
    c.iv0 = 0;
    while (c.iu0 < c.iu1 && share(c.iu0, c.iu0, 0, c.iv1) < kLeafMinProud) ++c.iu0;
    while (c.iu0 < c.iu1 && share(c.iu1, c.iu1, 0, c.iv1) < kLeafMinProud) --c.iu1;
    const double width = r.cell * (c.iu1 - c.iu0 + 1), height = r.cell * (c.iv1 + 1);
    if (width < o.door_min_width_m || width > o.door_max_width_m || height < o.door_min_height_m ||
        height > o.door_max_height_m)
      continue;
    // Proud all over, down to the floor (its lowest quarter too).
    if (share(c.iu0, c.iu1, 0, c.iv1) < kLeafMinProud ||
        share(c.iu0, c.iu1, 0, c.iv1 / 4) < kLeafMinProud)
      continue;
    // The face closes the leaf: two columns either side and two rows above
    // (scan lines a cell apart leave every other one unseen).
    auto face = [&](int u0, int u1, int v0, int v1) {
      int n, t;
      CountProud(proud, r, u0, u1, v0, v1, &n, &t);
      return n >= kLeafMinSeenAround * (u1 - u0 + 1) * (v1 - v0 + 1) &&
             t <= kLeafMaxProudAround * n;
    };
    if (c.iu0 < 2 || c.iu1 + 2 >= r.nu || c.iv1 + 2 >= r.nv ||
        !face(c.iu0 - 2, c.iu0 - 1, 0, c.iv1) || !face(c.iu1 + 1, c.iu1 + 2, 0, c.iv1) ||
        !face(c.iu0, c.iu1, c.iv1 + 1, c.iv1 + 2))
      continue;
    TrimDoor d;
    if (!ClosedDoor(r, w, c.iu0, c.iu1, height, o, &d.opening)) continue;
    d.support = c.support;
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace

std::vector<TrimDoor> TrimDoors(const WorkingCloud& cloud, const Plane& w, const WallRaster& r,
                                const std::vector<int32_t>& near_face, const OpeningOptions& o) {
  std::vector<TrimDoor> out;
  if (!(o.door_trim_max_m > 0) || r.nu < 3 || r.nv < 3) return out;
  const std::vector<int8_t> proud = ProudCells(cloud, w, r, near_face, o);
  const std::vector<Jamb> jambs = FindJambs(proud, r, o);
  // Jamb pairs that close a door, narrowest first: of two doors side by side
  // whose shared-wall jamb was seen poorly, the pair around the other door
  // is a door, the pair spanning both doors and the wall between is not.
  // Each jamb belongs to one door; doors do not overlap.
  std::vector<std::pair<size_t, size_t>> pairs;
  std::vector<TrimDoor> doors;
  for (size_t i = 0; i + 1 < jambs.size(); ++i)
    for (size_t j = i + 1; j < jambs.size(); ++j) {
      TrimDoor d;
      if (!DoorBetween(proud, r, w, jambs[i], jambs[j], o, &d)) continue;
      pairs.emplace_back(i, j);
      doors.push_back(std::move(d));
    }
  std::vector<size_t> order(doors.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return doors[a].opening.width_m < doors[b].opening.width_m;
  });
  std::vector<char> used(jambs.size(), 0);
  for (size_t k : order) {
    const auto [i, j] = pairs[k];
    if (std::any_of(used.begin() + i, used.begin() + j + 1, [](char u) { return u != 0; }))
      continue;
    std::fill(used.begin() + i, used.begin() + j + 1, 1);
    out.push_back(std::move(doors[k]));
  }
  for (TrimDoor& d : ProudLeaves(proud, r, w, o)) out.push_back(std::move(d));
  return out;
}

}  // namespace scan2bim::stages::internal
