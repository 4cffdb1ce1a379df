// Stage "classify", enclosure rule: a floor is inside the walls found. One
// seen through a doorway or window (the ground outside, a floor beyond the
// scan) has walls on fewer sides than the scan has. Ceilings stay: nothing
// outside faces down a room height above the floor but the building itself
// (eaves, a canopy, a ceiling beyond a doorway).
#include "internal/classify_enclosure.h"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "internal/classify_walls.h"

namespace scan2bim::stages::internal {
namespace {

// Inliers sampled per plane by the origin-over and enclosure tests: enough
// for a vote, bounded cost on million-point planes.
constexpr size_t kOriginSamples = 400;
constexpr size_t kEnclosureSamples = 200;
// A side has a wall when a wall normal has a cosine above this with it
// (about 26 deg; the missing-wall rule in classify_walls.cc uses 20 deg).
constexpr double kEnclosureSideCos = 0.9;
// A ray hits a wall segment extended by this share at both ends (corners
// where two segments do not quite meet).
constexpr double kRaySegmentSlack = 0.05;
// An origin this close in plan to a slab's inliers stands over the slab.
constexpr double kOriginOverSlabM = 0.5;

// A slab with a sensor origin (real or virtual) standing over it, on its
// seen side, was scanned from inside its room, not through an opening: a
// short-range camera in a large hall sees no walls around the floor it stands on.
bool HasOriginOver(const WorkingCloud& cloud, const Plane& p) {
  const size_t step = std::max<size_t>(1, p.inliers.size() / kOriginSamples);
  for (const Eigen::Vector3f& o : cloud.sensor_origins) {
    if ((o.z() - p.centroid.z()) * p.normal.z() <= 0) continue;
    if (o.x() < p.min.x() || o.x() > p.max.x() || o.y() < p.min.y() || o.y() > p.max.y()) continue;
    for (size_t k = 0; k < p.inliers.size(); k += step) {
      const Eigen::Vector3f& q = cloud.points[p.inliers[k]];
      if ((q.head<2>() - o.head<2>()).squaredNorm() < kOriginOverSlabM * kOriginOverSlabM)
        return true;
    }
  }
  return false;
}

// A wall's face on the plan, between its inliers' extremes.
struct Segment {
  Eigen::Vector2d a, b;
};

std::vector<Segment> WallSegments(const WorkingCloud& cloud, const std::vector<int>& walls,
                                  const std::vector<Plane>& planes) {
  std::vector<Segment> segs;
  for (int id : walls) {
    const Plane& w = planes[id];
    Eigen::Vector2d n(w.normal.x(), w.normal.y());
    n.normalize();
    Eigen::Vector2d t(-n.y(), n.x());
    const auto [lo, hi] = Span(cloud, w, t);
    Eigen::Vector2d c = n * (n.dot(Eigen::Vector2d(w.centroid.x(), w.centroid.y())));
    segs.push_back({c + t * lo, c + t * hi});
  }
  return segs;
}

// Ray directions: the four sides of the largest wall's frame.
using Directions = std::array<Eigen::Vector2d, 4>;

Directions RayDirections(const std::vector<int>& walls, const std::vector<Plane>& planes) {
  const Plane* largest = &planes[walls[0]];
  for (int id : walls)
    if (planes[id].area_m2 > largest->area_m2) largest = &planes[id];
  Eigen::Vector2d a(largest->normal.x(), largest->normal.y());
  a.normalize();
  return {a, -a, Eigen::Vector2d(-a.y(), a.x()), Eigen::Vector2d(a.y(), -a.x())};
}

// Whether the ray from p along d meets a wall segment.
bool Hits(const std::vector<Segment>& segs, const Eigen::Vector2d& p, const Eigen::Vector2d& d) {
  for (const Segment& s : segs) {
    Eigen::Vector2d e = s.b - s.a;
    double den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < 1e-9) continue;
    Eigen::Vector2d w = s.a - p;
    double t = (w.x() * e.y() - w.y() * e.x()) / den;  // along the ray
    double u = (w.x() * d.y() - w.y() * d.x()) / den;  // along the segment
    if (t > 0 && u >= -kRaySegmentSlack && u <= 1 + kRaySegmentSlack) return true;
  }
  return false;
}

// How many sides the scan has walls on, seen from the whole scene.
int WalledSides(const std::vector<int>& walls, const std::vector<Plane>& planes,
                const Directions& dirs) {
  int sides = 0;
  for (const auto& d : dirs) {
    bool any = false;
    for (int id : walls)
      any |=
          Eigen::Vector2d(planes[id].normal.x(), planes[id].normal.y()).dot(d) > kEnclosureSideCos;
    sides += any;
  }
  return sides;
}

// Whether a quarter of p's sampled inliers have walls on `needed` sides.
bool Enclosed(const WorkingCloud& cloud, const Plane& p, const std::vector<Segment>& segs,
              const Directions& dirs, int needed) {
  size_t step = std::max<size_t>(1, p.inliers.size() / kEnclosureSamples), tested = 0, enclosed = 0;
  for (size_t k = 0; k < p.inliers.size(); k += step) {
    const auto& q = cloud.points[p.inliers[k]];
    Eigen::Vector2d xy(q.x(), q.y());
    int h = 0;
    for (const auto& d : dirs) h += Hits(segs, xy, d);
    ++tested;
    enclosed += h >= needed;
  }
  return enclosed * 4 >= tested;
}

}  // namespace

void DemoteUnenclosedSlabs(const WorkingCloud& cloud, const std::vector<int>& walls,
                           std::vector<Plane>* planes) {
  if (walls.empty()) return;
  const std::vector<Segment> segs = WallSegments(cloud, walls, *planes);
  const Directions dirs = RayDirections(walls, *planes);
  // Conservative: only slabs almost nowhere between two walls are outside;
  // real scans miss wall parts, so "enclosed" asks for two sides at most.
  const int needed = std::min(2, WalledSides(walls, *planes, dirs));
  for (Plane& p : *planes) {
    // Ceilings were demoted too before: the IFC SampleHouse's eaves, seen
    // through its north windows, were 4% of its Kinect sweep's ceiling points.
    if (p.cls != PointClass::kFloor) continue;
    if (HasOriginOver(cloud, p)) continue;
    if (!Enclosed(cloud, p, segs, dirs, needed)) {
      p.cls = PointClass::kOther;
      p.reason = "horizontal, but not enclosed by the walls (seen through an opening)";
    }
  }
}

}  // namespace scan2bim::stages::internal
