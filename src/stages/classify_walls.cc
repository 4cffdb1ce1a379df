// Stage "classify", wall rules: which vertical planes are walls (touching
// floor and ceiling, spanning the storey, gable walls under a roof), their
// in-line continuations and the missing wall of an empty side.
#include "internal/classify_walls.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "scan2bim/core/math.h"

namespace scan2bim::stages::internal {
namespace {

// A wall's floor and ceiling: slabs within this xy margin of its extent ...
constexpr double kLevelSearchMarginM = 0.5;
// ... and at most this far above its foot / below its top.
constexpr double kLevelSearchMarginZ = 0.3;
// A plane in line with a wall face has its normal within this angle (the
// planes stage merges coplanar pieces within 5 degrees).
constexpr double kInlineMaxAngleDeg = 5.0;
// An empty side has no wall normal within this angle of it.
constexpr double kSideMaxAngleDeg = 20.0;
// A missing-wall candidate spans this share of the storey (a cabinet does not).
constexpr double kMissingWallMinHeightShare = 0.4;
// ... and lies within this of the scan's boundary on its side.
constexpr double kMissingWallBoundaryM = 0.5;

bool Overlaps(const Plane& a, const Plane& b, double m) {
  return a.min.x() <= b.max.x() + m && b.min.x() <= a.max.x() + m && a.min.y() <= b.max.y() + m &&
         b.min.y() <= a.max.y() + m;
}

// Surfaces far outside every floor and ceiling (seen through windows or open
// sides) are not walls of the scanned building; true when there is no slab.
bool NearSlab(const Plane& p, const std::vector<Plane>& planes, double margin_m) {
  bool any_slab = false;
  for (const Plane& s : planes) {
    if (s.cls != PointClass::kFloor && s.cls != PointClass::kCeiling) continue;
    any_slab = true;
    if (Overlaps(p, s, margin_m)) return true;
  }
  return !any_slab;
}

// Height of plane p above (x, y); level planes (|n_z| >= cos_h) keep their
// centroid's, so that a degree of noise tilt does not move them far away.
double PlaneZAt(const Plane& p, double x, double y, double cos_h) {
  if (std::abs(p.normal.z()) >= cos_h) return p.centroid.z();
  return p.centroid.z() -
         (p.normal.x() * (x - p.centroid.x()) + p.normal.y() * (y - p.centroid.y())) / p.normal.z();
}

}  // namespace

// The missing-wall rule: a room is closed, so a Manhattan side without any
// wall takes its outermost large vertical plane (a wall mostly hidden behind
// furniture, or cut short at the top by the scan).
void PromoteMissingWalls(const WorkingCloud& cloud, const ClassifyOptions& o, double floor_z,
                         double ceiling_z, std::vector<Plane>* planes, std::vector<int>* walls) {
  if (walls->empty()) return;
  const Plane* largest = nullptr;
  for (int id : *walls)
    if (!largest || (*planes)[id].area_m2 > largest->area_m2) largest = &(*planes)[id];
  Eigen::Vector3d a(largest->normal.x(), largest->normal.y(), 0);
  a.normalize();
  const Eigen::Vector3d sides[4] = {a, -a, {-a.y(), a.x(), 0}, {a.y(), -a.x(), 0}};
  const double cos_side = std::cos(kSideMaxAngleDeg * kDeg);
  const double storey = ceiling_z - floor_z;
  for (const Eigen::Vector3d& d : sides) {
    bool has_wall = false;
    for (int id : *walls) has_wall |= (*planes)[id].normal.dot(d) > cos_side;
    if (has_wall) continue;
    double extreme = kInfinity;  // the scan's boundary on this side
    for (const auto& q : cloud.points) extreme = std::min(extreme, d.dot(q.cast<double>()));
    Plane* best = nullptr;
    for (Plane& p : *planes) {
      if (p.cls != PointClass::kOther || p.normal.dot(d) < cos_side) continue;
      if (p.area_m2 < o.missing_wall_min_area_m2 ||
          p.max.z() - p.min.z() < kMissingWallMinHeightShare * storey)
        continue;
      if (d.dot(p.centroid) > extreme + kMissingWallBoundaryM) continue;
      if (!NearSlab(p, *planes, o.wall_max_slab_distance_m)) continue;
      if (!best || d.dot(p.centroid) < d.dot(best->centroid)) best = &p;
    }
    if (best) {
      best->cls = PointClass::kWall;
      best->reason = "missing-wall rule: outermost vertical plane of an empty side";
      walls->push_back(best->id);
    }
  }
}

// Walls: vertical planes near a slab that reach the local ceiling and floor,
// or the ceiling and most of the storey when clutter hides their foot (door
// leaves and cupboards stop short of the ceiling). Returns their ids.
std::vector<int> ClassifyWalls(const ClassifyOptions& o, const Levels& global,
                               std::vector<Plane>* planes_ptr, std::vector<int>* cut_candidates) {
  std::vector<Plane>& planes = *planes_ptr;
  const double sin_v = std::sin(o.vertical_tol_deg * kDeg);
  const double cos_h = std::cos(o.horizontal_tol_deg * kDeg);
  std::vector<int> wall_ids;
  for (Plane& p : planes) {
    if (std::abs(p.normal.z()) > sin_v) continue;
    std::optional<double> floor_z, ceiling_z, eaves_z;
    const double cx = p.centroid.x(), cy = p.centroid.y();
    for (const Plane& s : planes) {
      if (!Overlaps(p, s, kLevelSearchMarginM)) continue;
      if (s.cls == PointClass::kCeiling && s.sloped)
        eaves_z = std::min(eaves_z.value_or(s.min.z()), double(s.min.z()));
      const double sz = PlaneZAt(s, cx, cy, cos_h);
      if (s.cls == PointClass::kFloor && sz <= p.min.z() + kLevelSearchMarginZ)
        floor_z = std::max(floor_z.value_or(sz), sz);
      if (s.cls == PointClass::kCeiling && sz >= p.max.z() - kLevelSearchMarginZ)
        ceiling_z = std::min(ceiling_z.value_or(sz), sz);
    }
    p.level_floor_z = floor_z.value_or(global.floor);
    p.level_ceiling_z =
        ceiling_z.value_or(std::max(global.ceiling, p.level_floor_z + o.min_room_height_m));
    const double storey = p.level_ceiling_z - p.level_floor_z;
    const double height = p.max.z() - p.min.z();
    const double length = std::hypot(p.max.x() - p.min.x(), p.max.y() - p.min.y());
    // A plane that stays clutter says which wall test it failed (report.json).
    if (length < o.min_wall_length_m) {
      p.reason = "vertical, narrower than min_wall_length_m";
      continue;
    }
    // The top of a wall is often thinly sampled (grazing rays near the
    // ceiling), so a tall wall may stop up to twice the contact short of it.
    const bool top = p.max.z() >= p.level_ceiling_z - o.contact_m;
    const bool near_top = p.max.z() >= p.level_ceiling_z - 2 * o.contact_m;
    const bool bottom = p.min.z() <= p.level_floor_z + o.contact_m;
    // Far from the slab planes only a plane from the storey's floor level to
    // its ceiling level within contact: a far room's floor and ceiling, seen
    // at grazing incidence from a station metres away, may be too sparse to
    // form planes (Office_A level 2: 35 points/m2, its end wall 4 m beyond
    // them), while a surface seen through an opening is cut off by it.
    if (!NearSlab(p, planes, o.wall_max_slab_distance_m) &&
        !(top && bottom && p.max.z() <= p.level_ceiling_z + o.contact_m &&
          p.min.z() >= p.level_floor_z - o.contact_m)) {
      p.reason = "vertical, beyond wall_max_slab_distance_m of every floor and ceiling";
      continue;
    }
    const bool large =
        height >= o.min_wall_height_ratio * storey && p.area_m2 >= o.min_wall_area_m2;
    // Under a roof the ceiling over a gable wall rises to the ridge, which a
    // short-range sensor does not reach: rising from the floor past the eaves
    // is what no furniture does.
    const bool gable = bottom && large && eaves_z && p.max.z() >= *eaves_z + o.contact_m;
    if ((top && bottom) || (near_top && large) || gable) {
      p.cls = PointClass::kWall;
      p.reason = (top || near_top) ? (bottom ? "vertical, touches floor and ceiling"
                                             : "vertical, spans the storey")
                                   : "vertical, from the floor past the eaves of a sloped ceiling";
      wall_ids.push_back(p.id);
    } else {
      p.reason = !near_top ? "vertical, stops short of the ceiling"
                           : "vertical, not floor to ceiling and too small a share of the storey "
                             "(min_wall_height_ratio, min_wall_area_m2)";
      // Short only of a level no ceiling plane shows: the data may end there.
      if (!near_top && bottom && large && !ceiling_z && !eaves_z) cut_candidates->push_back(p.id);
    }
  }
  return wall_ids;
}

// Walls continue along their lines: a vertical plane coplanar with a wall
// face, close to it along the face and spanning most of the storey is the
// same wall's next piece (between columns, past a doorway), even where a far,
// sparse scan leaves its contacts a sample spacing short. Chains repeat.
void ExtendWallLines(const WorkingCloud& cloud, const ClassifyOptions& o,
                     std::vector<Plane>* planes_ptr, std::vector<int>* wall_ids) {
  std::vector<Plane>& planes = *planes_ptr;
  const double sin_v = std::sin(o.vertical_tol_deg * kDeg);
  const double cos_line = std::cos(kInlineMaxAngleDeg * kDeg);
  for (bool changed = true; changed;) {
    changed = false;
    for (Plane& p : planes) {
      if (p.cls != PointClass::kOther || std::abs(p.normal.z()) > sin_v) continue;
      if (std::hypot(p.max.x() - p.min.x(), p.max.y() - p.min.y()) < o.min_wall_length_m) continue;
      const Eigen::Vector2d n = p.normal.head<2>().normalized();
      const Eigen::Vector2d t(-n.y(), n.x());
      std::optional<std::pair<double, double>> own;
      for (size_t k = 0; k < wall_ids->size() && p.cls == PointClass::kOther; ++k) {
        const Plane& w = planes[(*wall_ids)[k]];
        if (w.normal.dot(p.normal) < cos_line) continue;
        const double offset_tol =
            std::max(o.inline_wall_max_offset_m, 2 * std::max(p.noise_sigma_m, w.noise_sigma_m));
        if (std::abs(w.Distance(p.centroid)) > offset_tol) continue;
        const double storey = w.level_ceiling_z - w.level_floor_z;
        if (p.max.z() - p.min.z() < o.min_wall_height_ratio * storey) continue;
        if (p.max.z() < w.level_floor_z || p.min.z() > w.level_ceiling_z) continue;
        if (!own) own = Span(cloud, p, t);
        const auto [wlo, whi] = Span(cloud, w, t);
        const double gap = std::max(own->first - whi, wlo - own->second);
        if (gap > o.inline_wall_max_gap_m) continue;
        p.cls = PointClass::kWall;
        p.reason = "vertical, in line with wall plane " + std::to_string(w.id);
        p.level_floor_z = w.level_floor_z;
        p.level_ceiling_z = w.level_ceiling_z;
        wall_ids->push_back(p.id);
        changed = true;
      }
    }
  }
}

// The extent of a plane's inliers along the horizontal direction t.
std::pair<double, double> Span(const WorkingCloud& cloud, const Plane& p,
                               const Eigen::Vector2d& t) {
  double lo = kInfinity, hi = -kInfinity;
  for (int32_t i : p.inliers) {
    const double s = t.dot(cloud.points[i].head<2>().cast<double>());
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  return {lo, hi};
}

}  // namespace scan2bim::stages::internal
