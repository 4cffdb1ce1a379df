#include "scan2bim/stages/detect_openings.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <numeric>
#include <thread>

#include "internal/openings_merge.h"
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

using stages::internal::AddInliers;
using stages::internal::BandPoint;
using stages::internal::CellRect;
using stages::internal::Found;
using stages::internal::JoinPane;
using stages::internal::KeepBest;
using stages::internal::PlaneWithId;
using stages::internal::WallRaster;

constexpr double kDeg = M_PI / 180.0;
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

}  // namespace

std::vector<Opening> DetectOpenings(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                                    const OpeningOptions& options) {
  options.Check();
  std::vector<Found> found = OpeningsOfWalls(cloud, planes, options);
  std::vector<Opening> out;
  std::vector<std::array<double, 4>> out_sigma;
  for (const Found* f : KeepBest(cloud, planes, &found, options)) {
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
