#include "scan2bim/stages/detect_openings.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <numeric>
#include <thread>

#include "internal/openings_raster.h"
#include "internal/openings_trim.h"
#include "internal/parallel_for.h"
#include "internal/plane_lookup.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/options.h"

namespace scan2bim {

void OpeningOptions::Check() const {
  CheckOptionRanges("openings", *this);
  auto fail = [](const std::string& cause) { throw Error("openings", "", cause); };
  if (!(door_leaf_max_length_m > door_leaf_min_length_m))
    fail("door_leaf_max_length_m must exceed door_leaf_min_length_m");
  if (!(opening_depth_max_m > opening_behind_min_m))
    fail("opening_depth_max_m must exceed opening_behind_min_m");
  if (!(door_leaf_max_offset_m > door_leaf_min_offset_m))
    fail("door_leaf_max_offset_m must exceed door_leaf_min_offset_m");
  if (!(door_max_height_m >= door_min_height_m) || !(door_max_width_m >= door_min_width_m))
    fail("door_max_height_m and door_max_width_m must be >= their minimum");
}

namespace {

using stages::internal::BandPoint;
using stages::internal::CellRect;
using stages::internal::PlaneWithId;
using stages::internal::WallRaster;

constexpr double kDeg = M_PI / 180.0;
// Rows of the pier test between two windows (a few raster cells).
constexpr double kPierRowM = 0.1;

struct Found {
  Opening opening;
  int64_t support;
  double u;
  Eigen::Vector2d t;            // the host face's u direction
  std::array<double, 4> sigma;  // edge uncertainty: left, right (along t), bottom, top
};

// Points within the wall's depth that may be trim, besides w's inliers and
// band: on no plane, or on a small vertical plane that is no wall (a depth
// camera's noisy trim strips grow into such pieces, their normals tilted).
// Not the wall-ceiling junction's tilted pieces, nor another wall's points.
std::vector<int32_t> TrimCandidates(const Plane& w, const std::vector<Plane>& planes,
                                    const std::vector<int>& plane_of,
                                    const std::vector<BandPoint>& band, const OpeningOptions& o) {
  const double sin_tilt = std::sin(o.opening_parallel_tol_deg * kDeg);
  std::vector<int32_t> out;
  for (const BandPoint& b : band) {
    const int k = plane_of[b.index];
    if (k >= 0 && (&planes[k] == &w || planes[k].cls == PointClass::kWall ||
                   std::abs(planes[k].normal.z()) > sin_tilt))
      continue;
    if (k < 0 && std::binary_search(w.band.begin(), w.band.end(), b.index)) continue;
    out.push_back(b.index);
  }
  return out;
}

// Adds the points of `from` to an opening's inliers (sorted, each once).
void AddInliers(const std::vector<int32_t>& from, Opening* to) {
  to->inliers.insert(to->inliers.end(), from.begin(), from.end());
  std::sort(to->inliers.begin(), to->inliers.end());
  to->inliers.erase(std::unique(to->inliers.begin(), to->inliers.end()), to->inliers.end());
}

// Both faces of a wall see the same opening, often one much better (the other
// at grazing incidence, or hidden by the open leaf): each edge is taken from
// the face that saw it best.
void MergeFaces(const Found& f, Found* g) {
  Opening& a = g->opening;
  const Opening& b = f.opening;
  const bool flip = f.t.dot(g->t) < 0;
  const double ua = g->t.dot(a.center.head<2>()), ub = g->t.dot(b.center.head<2>());
  double lo = ua - 0.5 * a.width_m, hi = ua + 0.5 * a.width_m;
  const double b_lo = ub - 0.5 * b.width_m, b_hi = ub + 0.5 * b.width_m;
  const double s_lo = flip ? f.sigma[1] : f.sigma[0], s_hi = flip ? f.sigma[0] : f.sigma[1];
  if (s_lo < g->sigma[0]) lo = b_lo, g->sigma[0] = s_lo;
  if (s_hi < g->sigma[1]) hi = b_hi, g->sigma[1] = s_hi;
  const double floor_z = a.center.z() - 0.5 * a.height_m - a.bottom_m;
  double bot = a.center.z() - 0.5 * a.height_m, top = a.center.z() + 0.5 * a.height_m;
  if (f.sigma[2] < g->sigma[2]) bot = b.center.z() - 0.5 * b.height_m, g->sigma[2] = f.sigma[2];
  if (f.sigma[3] < g->sigma[3]) top = b.center.z() + 0.5 * b.height_m, g->sigma[3] = f.sigma[3];
  if (!(hi > lo && top > bot)) return;
  a.center.head<2>() += g->t * (0.5 * (lo + hi) - ua);
  a.center.z() = 0.5 * (bot + top);
  a.width_m = hi - lo;
  a.height_m = top - bot;
  a.bottom_m = bot - floor_z;
  AddInliers(b.inliers, &a);
}

// Wall face between two windows side by side (a pier, in line with the wall)
// keeps them apart; a mullion is window frame, set back in the reveal. Pier:
// face points of the host plane in at least opening_enclosed_ratio of the
// 10 cm rows of the strip between the panes.
bool PierBetween(const WorkingCloud& cloud, const std::vector<Plane>& planes, const Opening& a,
                 const Opening& b, const OpeningOptions& o) {
  const Plane* host = PlaneWithId(planes, a.host_plane);
  if (!host) return false;
  Eigen::Vector2d dir = (b.center - a.center).head<2>();
  const double dist = dir.norm();
  dir /= dist;
  const double u0 = dir.dot(a.center.head<2>()) + 0.5 * a.width_m;
  const double u1 = dir.dot(a.center.head<2>()) + dist - 0.5 * b.width_m;
  const double z0 = std::max(a.center.z() - 0.5 * a.height_m, b.center.z() - 0.5 * b.height_m);
  const double z1 = std::min(a.center.z() + 0.5 * a.height_m, b.center.z() + 0.5 * b.height_m);
  if (!(u1 > u0) || !(z1 > z0)) return false;
  const int rows = std::max(1, static_cast<int>(std::floor((z1 - z0) / kPierRowM)));
  std::vector<char> hit(rows, 0);
  for (int32_t i : host->inliers) {
    const Eigen::Vector3d p = cloud.points[i].cast<double>();
    const double u = dir.dot(p.head<2>());
    if (u < u0 || u > u1 || p.z() < z0 || p.z() >= z1) continue;
    if (std::abs(host->Distance(p)) > o.opening_face_tol_m) continue;
    hit[std::min(rows - 1, static_cast<int>((p.z() - z0) / kPierRowM))] = 1;
  }
  return std::count(hit.begin(), hit.end(), 1) >= o.opening_enclosed_ratio * rows;
}

// A doorway in its host wall's plan axes: n the wall normal, t along it, the
// jambs at u = jamb[0], jamb[1] (uc between them).
struct Doorway {
  Eigen::Vector2d n, t;
  double uc = 0, jamb[2] = {0, 0};
};

// The leaf plane whose hinge end lies nearest a jamb: which plane and jamb,
// the hinge's u, and the leaf's length when it was seen whole (else 0).
struct LeafMatch {
  int plane = -1, side = 0;
  double du = kInf, u = 0, length = 0;
};

// The leaf candidates of a door (or of a window hiding a doorway's lower
// part, `hidden_door`): vertical planes of class other not yet taken, a
// door's height (hidden: their top at the opening's top), a leaf's length,
// with an end near a jamb (further for a poorly seen jamb).
LeafMatch FindLeaf(const std::vector<Plane>& planes, const std::vector<char>& taken,
                   const Plane& host, const Doorway& w, const std::array<double, 4>& sigma,
                   bool hidden_door, double floor_z, double top, const OpeningOptions& o) {
  const double poor = 0.5 * o.opening_cell_m;
  const double sin_tilt = std::sin(o.opening_parallel_tol_deg * kDeg);  // leaves are vertical
  LeafMatch m;
  for (size_t k = 0; k < planes.size(); ++k) {
    const Plane& p = planes[k];
    if (taken[k] || p.cls != PointClass::kOther || std::abs(p.normal.z()) > sin_tilt) continue;
    const double h = p.max.z() - p.min.z();
    if (h > o.door_max_height_m + o.door_leaf_slack_m) continue;
    if (hidden_door) {
      // Seen above what hid the doorway: its top at the opening's top.
      if (h < o.door_leaf_min_seen_ratio * o.door_min_height_m ||
          std::abs(p.max.z() - top) > o.door_floor_contact_m + o.door_leaf_slack_m)
        continue;
    } else if (h < o.door_min_height_m - o.door_leaf_height_slack_m ||
               p.min.z() > floor_z + o.door_floor_contact_m + o.door_leaf_slack_m) {
      continue;
    }
    // The hinge: one end of the leaf's trace near a jamb of the doorway.
    const Eigen::Vector2d a(p.min.x(), p.min.y()), b(p.max.x(), p.max.y());
    const double length = (b - a).norm();
    if (length > o.door_leaf_max_length_m + o.door_leaf_slack_m ||
        length < o.door_leaf_min_length_m)
      continue;
    for (const Eigen::Vector2d& end :
         {a, b, Eigen::Vector2d(a.x(), b.y()), Eigen::Vector2d(b.x(), a.y())}) {
      const double dn = std::abs(w.n.dot(end) - w.n.dot(host.centroid.head<2>()));
      if (dn >= o.door_leaf_hinge_m + o.opening_depth_max_m) continue;
      const double u = w.t.dot(end);
      for (int side = 0; side < 2; ++side) {
        // A poorly seen jamb may be off by more than the hinge tolerance.
        const double reach = o.door_leaf_hinge_m + (sigma[side] >= poor ? sigma[side] : 0);
        const double du = std::abs(u - w.jamb[side]);
        if (du < reach && du < m.du) {
          m.plane = static_cast<int>(k), m.side = side, m.du = du, m.u = u;
          // A leaf seen whole (floor to its top) gives the doorway's width.
          m.length = p.min.z() <= floor_z + o.door_floor_contact_m + 0.1 ? length : 0;
        }
      }
    }
  }
  return m;
}

// An open or ajar door's leaf stands in the room as its own small vertical
// plane, hinged at a jamb: give its points to the door (class door in the
// labels). Only planes of class other qualify, so no wall or door is created.
// Where a jamb was poorly seen (sigma at least half a raster cell: the leaf
// itself or a grazing view hid it), the leaf measures the doorway: its hinge
// end is that jamb, and its length the doorway's width.
void AttachDoorLeaves(const std::vector<Plane>& planes, const OpeningOptions& o,
                      const std::vector<std::array<double, 4>>& sigma,
                      std::vector<Opening>* openings) {
  std::vector<char> taken(planes.size(), 0), glimpse(openings->size(), 0);
  const double poor = 0.5 * o.opening_cell_m;
  for (size_t d = 0; d < openings->size(); ++d) {
    Opening& door = (*openings)[d];
    const double floor_z = door.center.z() - 0.5 * door.height_m - door.bottom_m;
    const double top = door.center.z() + 0.5 * door.height_m;
    // A "window" whose lower edge nobody saw, as high as a door: the open
    // leaf standing in front of it hid the doorway's lower part.
    const bool hidden_door = door.cls == PointClass::kWindow && sigma[d][2] >= poor &&
                             top - floor_z >= o.door_min_height_m &&
                             top - floor_z <= o.door_max_height_m;
    // Of those, one whose sill may lie anywhere down to the floor (no wall
    // closes it, no shadow explains it) and as wide as a door is the upper
    // part of a doorway seen past what hid its foot: a door when its leaf is
    // found, else dropped (no window there either).
    glimpse[d] = hidden_door && sigma[d][2] >= door.bottom_m - o.door_floor_contact_m &&
                 door.width_m >= o.door_min_width_m && door.width_m <= o.door_max_width_m;
    if (!(door.cls == PointClass::kDoor && door.state == "open") && !hidden_door) continue;
    if (door.host_plane < 0) continue;
    const Plane* host = PlaneWithId(planes, door.host_plane);
    if (!host) continue;
    Doorway w;
    w.n = host->normal.head<2>().normalized();
    w.t = Eigen::Vector2d(-w.n.y(), w.n.x());
    w.uc = w.t.dot(door.center.head<2>());
    w.jamb[0] = w.uc - 0.5 * door.width_m;
    w.jamb[1] = w.uc + 0.5 * door.width_m;
    const LeafMatch m = FindLeaf(planes, taken, *host, w, sigma[d], hidden_door, floor_z, top, o);
    if (m.plane < 0) continue;
    // The doorway's extent: a poorly seen jamb at the hinge, the other one a
    // whole leaf's length away when it was poorly seen too.
    double lo = w.jamb[0], hi = w.jamb[1];
    if (sigma[d][m.side] >= poor) {
      (m.side == 0 ? lo : hi) = m.u;
      if (sigma[d][1 - m.side] >= poor && m.length > 0)
        (m.side == 0 ? hi : lo) = m.u + (m.side == 0 ? m.length : -m.length);
    }
    const bool valid = hi - lo >= o.door_min_width_m && hi - lo <= o.door_max_width_m;
    if (hidden_door && !valid) continue;  // too narrow a glimpse for a doorway
    taken[m.plane] = 1;
    AddInliers(planes[m.plane].inliers, &door);
    if (hidden_door) {
      glimpse[d] = 0;
      door.cls = PointClass::kDoor;
      door.state = "open";
      door.parts = 1;
      door.bottom_m = 0;
      door.height_m = top - floor_z;
      door.center.z() = floor_z + 0.5 * door.height_m;
    }
    if (!valid) continue;
    door.center.head<2>() += w.t * (0.5 * (lo + hi) - w.uc);
    door.width_m = hi - lo;
  }
  size_t kept = 0;
  for (size_t d = 0; d < openings->size(); ++d) {
    if (glimpse[d]) continue;
    if (kept != d) (*openings)[kept] = std::move((*openings)[d]);
    ++kept;
  }
  openings->resize(kept);
}

// The openings of one wall: rectangles of the raster's candidates, blind
// doorways and closed doors found by their trim, each with the band points
// inside it.
std::vector<Found> OpeningsOfWall(const WorkingCloud& cloud,
                                  const stages::internal::RasterPointIndex& index, const Plane& w,
                                  const std::vector<Plane>& planes,
                                  const std::vector<int>& plane_of, const OpeningOptions& options) {
  std::vector<Found> found;
  std::vector<BandPoint> band;
  const WallRaster r =
      stages::internal::BuildRaster(cloud, index, w, planes, plane_of, options, &band);
  auto add = [&](Opening op, int64_t support, const std::array<double, 4>& sigma) {
    const double u = r.t.dot(op.center.head<2>());
    const double h0 = op.center.z() - 0.5 * op.height_m;
    for (const BandPoint& b : band)
      if (std::abs(b.u - u) <= 0.5 * op.width_m && b.v >= h0 && b.v <= h0 + op.height_m)
        op.inliers.push_back(b.index);
    found.push_back({std::move(op), support, u, r.t, sigma});
  };
  const bool verbose = GetLogLevel() >= LogLevel::kVerbose;
  for (const CellRect& c : stages::internal::Candidates(r, options)) {
    Opening op;
    std::array<double, 4> sigma;
    std::string why;
    const bool ok =
        stages::internal::FitOpening(r, w, c, options, &op, &sigma, verbose ? &why : nullptr);
    if (verbose) {
      char buf[120];
      std::snprintf(buf, sizeof buf, "openings: plane %d candidate u %.2f..%.2f v %.2f..%.2f, ",
                    w.id, r.U(c.iu0), r.U(c.iu1 + 1), r.V(c.iv0), r.V(c.iv1 + 1));
      LogVerbose(buf + why);
    }
    if (ok) add(std::move(op), c.support, sigma);
  }
  for (const CellRect& c : stages::internal::BlindDoorways(r, options)) {
    Opening op;
    std::array<double, 4> sigma;
    if (stages::internal::FitOpening(r, w, c, options, &op, &sigma) && op.cls == PointClass::kDoor)
      add(std::move(op), 0, sigma);
  }
  // Trim edges are sharp: a cell's half as their uncertainty.
  const double half = 0.5 * r.cell;
  for (stages::internal::TrimDoor& d : stages::internal::TrimDoors(
           cloud, w, r, TrimCandidates(w, planes, plane_of, band, options), options))
    add(std::move(d.opening), d.support, {half, half, half, half});
  return found;
}

// Every wall's openings, in wall order. Walls are independent: one worker per
// core takes every n-th wall; the results keep the wall order, so they do
// not depend on the thread count.
std::vector<Found> OpeningsOfWalls(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                                   const OpeningOptions& options) {
  std::vector<int> plane_of(cloud.size(), -1);  // index into planes
  for (size_t k = 0; k < planes.size(); ++k)
    for (int32_t i : planes[k].inliers) plane_of[i] = static_cast<int>(k);
  std::vector<const Plane*> walls;
  for (const Plane& w : planes)
    if (w.cls == PointClass::kWall && w.inliers.size() >= 3) walls.push_back(&w);
  std::vector<std::vector<Found>> per_wall(walls.size());
  const stages::internal::RasterPointIndex index(cloud);
  const size_t n_threads = std::min<size_t>(walls.size(), stages::internal::WorkerThreads());
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> failed(n_threads);
  for (size_t t = 0; t < n_threads; ++t)
    pool.emplace_back([&, t] {
      try {
        for (size_t k = t; k < walls.size(); k += n_threads)
          per_wall[k] = OpeningsOfWall(cloud, index, *walls[k], planes, plane_of, options);
      } catch (...) {
        failed[t] = std::current_exception();
      }
    });
  for (auto& th : pool) th.join();
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
  std::vector<Found> found;
  for (auto& v : per_wall)
    for (Found& f : v) found.push_back(std::move(f));
  return found;
}

// Duplicates (both faces of a wall, pieces of one opening): the best
// supported one stays, merged with its twin on the other face; the rest by
// host plane, then along it.
std::vector<Found*> KeepBest(std::vector<Found>* found, const OpeningOptions& options) {
  std::vector<size_t> order(found->size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return (*found)[a].support > (*found)[b].support; });
  std::vector<Found*> kept;
  const double cos_parallel = std::cos(options.opening_parallel_tol_deg * kDeg);
  for (size_t k : order) {
    Found& f = (*found)[k];
    Found* dup = nullptr;
    for (Found* g : kept)
      if (!dup && g->opening.cls == f.opening.cls &&
          (g->opening.center - f.opening.center).norm() < options.opening_merge_m)
        dup = g;
    if (!dup) {
      kept.push_back(&f);
    } else if (dup->opening.host_plane != f.opening.host_plane &&
               std::abs(dup->t.dot(f.t)) > cos_parallel) {
      MergeFaces(f, dup);
    }
  }
  std::stable_sort(kept.begin(), kept.end(), [](const Found* a, const Found* b) {
    if (a->opening.host_plane != b->opening.host_plane)
      return a->opening.host_plane < b->opening.host_plane;
    return a->u < b->u;
  });
  return kept;
}

// A window divided by a mullion wider than the joining rule allows comes as
// two panes side by side: same sill and height, a bar-wide gap. Joins b into
// a when so.
bool JoinPane(const WorkingCloud& cloud, const std::vector<Plane>& planes, const Opening& b,
              const OpeningOptions& options, Opening* a) {
  if (b.cls != PointClass::kWindow || a->cls != PointClass::kWindow ||
      a->host_plane != b.host_plane)
    return false;
  Eigen::Vector2d dir = (b.center - a->center).head<2>();
  const double dist = dir.norm();
  const double gap = dist - 0.5 * (a->width_m + b.width_m);
  if (!(dist > 0 && gap <= options.window_mullion_max_m &&
        std::abs((a->center.z() - 0.5 * a->height_m) - (b.center.z() - 0.5 * b.height_m)) <=
            options.window_pane_tol_m &&
        std::abs(a->height_m - b.height_m) <= options.window_pane_tol_m &&
        !PierBetween(cloud, planes, *a, b, options)))
    return false;
  dir /= dist;
  const double lo = -0.5 * a->width_m, hi = dist + 0.5 * b.width_m;
  a->center.head<2>() += dir * (0.5 * (lo + hi));
  a->width_m = hi - lo;
  a->parts += b.parts;
  AddInliers(b.inliers, a);
  return true;
}

}  // namespace

std::vector<Opening> DetectOpenings(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                                    const OpeningOptions& options) {
  options.Check();
  std::vector<Found> found = OpeningsOfWalls(cloud, planes, options);
  std::vector<Opening> out;
  std::vector<std::array<double, 4>> out_sigma;
  for (const Found* f : KeepBest(&found, options)) {
    if (!out.empty() && JoinPane(cloud, planes, f->opening, options, &out.back())) {
      LogVerbose("openings: plane " + std::to_string(f->opening.host_plane) +
                 ": pane joined, window now " + std::to_string(out.back().width_m) + " m wide");
      continue;
    }
    out.push_back(f->opening);
    out_sigma.push_back(f->sigma);
    std::sort(out.back().inliers.begin(), out.back().inliers.end());
  }
  AttachDoorLeaves(planes, options, out_sigma, &out);
  return out;
}

}  // namespace scan2bim
