// Mesh scene preparation: floor / ceiling probes, synthetic surfaces, stations.
#include "internal/mesh_prepare.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "internal/mesh_rooms.h"
#include "internal/polygon.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim::sim::internal {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kProbeStepM = 0.5;        // probe spacing over a footprint
constexpr double kFloorProbeM = 0.5;       // floor probes start this far above floor_z
constexpr double kFloorToleranceM = 0.3;   // a floor within this of floor_z belongs to the room
constexpr double kCeilingProbeM = 1.0;     // ceiling probes start this far above the floor
constexpr double kCeilingAboveTopM = 0.3;  // a ceiling up to this far above the space top counts
constexpr double kOtherAsFloorM = 0.05;    // other products' top faces this near floor_z are floor
constexpr double kHorizontalMinNz = 0.9;
constexpr double kStationHeightM = 1.5;  // TLS centre / Kinect tilt axis above the floor
constexpr double kObstacleLowM = 0.1, kObstacleHighM = 2.0;  // obstacle band above the floor
constexpr int kMaxStationCandidates = 400;

// Probe points of one footprint triangle: its centroid and a grid inside it.
std::vector<Vector2d> Probes(const std::array<Vector2d, 3>& t) {
  std::vector<Vector2d> out = {(t[0] + t[1] + t[2]) / 3.0};
  Vector2d lo = t[0].cwiseMin(t[1]).cwiseMin(t[2]), hi = t[0].cwiseMax(t[1]).cwiseMax(t[2]);
  for (double x = std::floor(lo.x() / kProbeStepM + 0.5) * kProbeStepM; x <= hi.x();
       x += kProbeStepM)
    for (double y = std::floor(lo.y() / kProbeStepM + 0.5) * kProbeStepM; y <= hi.y();
         y += kProbeStepM)
      if (InTriangle2(t, {x, y})) out.emplace_back(x, y);
  return out;
}

// Height of the first surface along the ray that `accept` takes, passing
// through the others (furniture, fittings); nullopt when none within max_t.
// *hit_triangle: the accepted (split) triangle.
template <class Accept>
std::optional<double> FirstAccepted(const RayCaster& caster, Vector3d origin, const Vector3d& dir,
                                    double max_t, const Accept& accept, int* hit_triangle) {
  for (int k = 0; k < 32 && max_t > 0; ++k) {
    RayHit hit;
    if (!caster.Cast(origin, dir, max_t, &hit)) return std::nullopt;
    const Vector3d p = origin + hit.t * dir;
    if (accept(hit.triangle, p.z())) {
      *hit_triangle = hit.triangle;
      return p.z();
    }
    origin = p + 1e-4 * dir;
    max_t -= hit.t + 1e-4;
  }
  return std::nullopt;
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

class SurfaceBuilder {
 public:
  explicit SurfaceBuilder(MeshScene* m) : m_(m), tris_(Split(*m, &tag_)), caster_(tris_) {}

  // A floor surface, or an up-facing face of another product at the room's floor level.
  auto FloorTest(const MeshRoom& room) const {
    return [this, z = room.floor_z](int tri, double hit_z) {
      const LabelledTriangle& t = tris_[tri];
      if (t.cls == kFloor) return true;
      if (t.cls != kOther || std::abs(hit_z - z) > kOtherAsFloorM) return false;
      return (t.b - t.a).cross(t.c - t.a).normalized().z() > kHorizontalMinNz;
    };
  }

  void Room(int r) {
    MeshRoom& room = m_->rooms[r];
    std::vector<double> floors, ceilings;
    std::vector<bool> floor_missing(room.footprint.size()), ceiling_missing(room.footprint.size());
    size_t probes = 0;
    int hit = -1;
    for (size_t t = 0; t < room.footprint.size(); ++t)
      for (const Vector2d& p : Probes(room.footprint[t])) {
        ++probes;
        auto f = FirstAccepted(caster_, {p.x(), p.y(), room.floor_z + kFloorProbeM}, {0, 0, -1},
                               kFloorProbeM + kFloorToleranceM, FloorTest(room), &hit);
        if (f && std::abs(*f - room.floor_z) <= kFloorToleranceM) {
          floors.push_back(*f);
          if (tris_[hit].cls != kFloor) as_floor_.push_back(tag_[hit]);
        } else {
          floor_missing[t] = true;
        }
        const double z0 = room.floor_z + kCeilingProbeM;
        auto c = FirstAccepted(
            caster_, {p.x(), p.y(), z0}, {0, 0, 1}, room.top_z + kCeilingAboveTopM - z0,
            [&](int tri, double) { return tris_[tri].cls == kCeiling; }, &hit);
        if (c)
          ceilings.push_back(*c);
        else
          ceiling_missing[t] = true;
      }
    if (2 * floors.size() >= probes) room.floor_z = Median(floors);
    if (2 * ceilings.size() >= probes) room.ceiling_z = Median(ceilings);
    m_->synthetic_floor_triangles += Emit(room, floor_missing, room.floor_z, PointClass::kFloor);
    m_->synthetic_ceiling_triangles +=
        Emit(room, ceiling_missing, room.ceiling_z, PointClass::kCeiling);
  }

  // Up-facing faces of other products found as a room's floor (a footing,
  // the site) become class floor; returns their number.
  int Reclassify() {
    std::sort(as_floor_.begin(), as_floor_.end());
    as_floor_.erase(std::unique(as_floor_.begin(), as_floor_.end()), as_floor_.end());
    for (int t : as_floor_) m_->tri_class[t] = kFloor;
    return static_cast<int>(as_floor_.size());
  }

 private:
  // Adds the flagged footprint triangles at height z as one synthetic product.
  int Emit(const MeshRoom& room, const std::vector<bool>& missing, double z, PointClass cls) {
    int n = 0;
    const int product = static_cast<int>(m_->products.size());
    for (size_t t = 0; t < missing.size(); ++t) {
      if (!missing[t]) continue;
      const int v0 = static_cast<int>(m_->vertices.size());
      for (const Vector2d& p : room.footprint[t]) m_->vertices.emplace_back(p.x(), p.y(), z);
      // Floors face up, ceilings down (footprints may come in either orientation).
      const auto& f = room.footprint[t];
      const bool ccw =
          (f[1] - f[0]).x() * (f[2] - f[0]).y() - (f[1] - f[0]).y() * (f[2] - f[0]).x() > 0;
      const bool up = cls == PointClass::kFloor;
      m_->triangles.push_back(ccw == up ? std::array<int, 3>{v0, v0 + 1, v0 + 2}
                                        : std::array<int, 3>{v0, v0 + 2, v0 + 1});
      m_->tri_product.push_back(product);
      m_->tri_class.push_back(static_cast<int>(cls));
      ++n;
    }
    if (n) {
      MeshProduct p;
      p.name =
          std::string(cls == PointClass::kFloor ? "synthetic floor of " : "synthetic ceiling of ") +
          room.name;
      p.role = "synthetic";
      p.storey = room.storey;
      p.cls = static_cast<int>(cls);
      m_->products.push_back(p);
    }
    return n;
  }

  // The scene's triangles for the ray caster; tags: the mesh triangle of each piece.
  static std::vector<LabelledTriangle> Split(const MeshScene& m, std::vector<int>* tags) {
    std::vector<LabelledTriangle> out;
    for (size_t i = 0; i < m.triangles.size(); ++i) {
      LabelledTriangle t;
      t.a = m.vertices[m.triangles[i][0]];
      t.b = m.vertices[m.triangles[i][1]];
      t.c = m.vertices[m.triangles[i][2]];
      t.cls = m.tri_class[i];
      SplitLong(t, static_cast<int>(i), &out, tags);
    }
    return out;
  }

  static constexpr int kFloor = static_cast<int>(PointClass::kFloor);
  static constexpr int kCeiling = static_cast<int>(PointClass::kCeiling);
  static constexpr int kOther = static_cast<int>(PointClass::kOther);
  MeshScene* m_;
  std::vector<int> tag_;  // mesh triangle of each split triangle (filled before tris_)
  std::vector<LabelledTriangle> tris_;
  std::vector<int> as_floor_;  // mesh triangles of other products taken for floors
  RayCaster caster_;
};

double PointTriangleDistance2(const Vector2d& p, const std::array<Vector2d, 3>& t) {
  if (InTriangle2(t, p)) return 0;
  double d = kInf;
  for (int k = 0; k < 3; ++k) d = std::min(d, PointSegmentDistance(p, t[k], t[(k + 1) % 3]));
  return d;
}

// Obstacles of a room: triangles (other than floors / ceilings) reaching into
// the band above its floor, near its footprint, projected to 2D.
std::vector<std::array<Vector2d, 3>> Obstacles(const MeshScene& m, const MeshRoom& room,
                                               const Vector2d& lo, const Vector2d& hi) {
  std::vector<std::array<Vector2d, 3>> out;
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    const int c = m.tri_class[i];
    if (c == static_cast<int>(PointClass::kFloor) || c == static_cast<int>(PointClass::kCeiling))
      continue;
    const auto& t = m.triangles[i];
    const Vector3d &a = m.vertices[t[0]], &b = m.vertices[t[1]], &d = m.vertices[t[2]];
    const Vector3d mn = a.cwiseMin(b).cwiseMin(d), mx = a.cwiseMax(b).cwiseMax(d);
    if (mx.z() < room.floor_z + kObstacleLowM || mn.z() > room.floor_z + kObstacleHighM) continue;
    if (mx.x() < lo.x() || mn.x() > hi.x() || mx.y() < lo.y() || mn.y() > hi.y()) continue;
    out.push_back({a.head<2>(), b.head<2>(), d.head<2>()});
  }
  return out;
}

SceneStation RoomStation(const MeshScene& m, const MeshRoom& room) {
  Vector2d lo = room.footprint[0][0], hi = lo;
  for (const auto& t : room.footprint)
    for (const auto& v : t) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  const auto obstacles = Obstacles(m, room, lo.array() - 1.0, hi.array() + 1.0);
  const Vector2d ext = hi - lo;
  const double step = std::max(0.2, std::sqrt(ext.x() * ext.y() / kMaxStationCandidates));
  Vector2d best = (room.footprint[0][0] + room.footprint[0][1] + room.footprint[0][2]) / 3.0;
  double best_score = -1;
  for (double x = lo.x() + 0.5 * step; x < hi.x(); x += step)
    for (double y = lo.y() + 0.5 * step; y < hi.y(); y += step) {
      const Vector2d p(x, y);
      if (std::none_of(room.footprint.begin(), room.footprint.end(),
                       [&](const auto& t) { return InTriangle2(t, p); }))
        continue;
      double score = kInf;
      for (size_t k = 0, n = room.polygon.size(); k < n; ++k)
        score =
            std::min(score, PointSegmentDistance(p, room.polygon[k], room.polygon[(k + 1) % n]));
      for (const auto& t : obstacles) {
        if (score <= best_score) break;  // cannot win any more
        score = std::min(score, PointTriangleDistance2(p, t));
      }
      if (score > best_score) {
        best_score = score;
        best = p;
      }
    }
  SceneStation s;
  const double height = room.ceiling_z - room.floor_z;
  s.position =
      Vector3d(best.x(), best.y(),
               room.floor_z + (height >= 1.2 * kStationHeightM ? kStationHeightM : 0.5 * height));
  return s;
}

}  // namespace

void SplitLong(const LabelledTriangle& t, int tag, std::vector<LabelledTriangle>* out,
               std::vector<int>* tags, double max_edge_m) {
  const double ab = (t.b - t.a).squaredNorm(), bc = (t.c - t.b).squaredNorm(),
               ca = (t.a - t.c).squaredNorm();
  const double longest = std::max({ab, bc, ca});
  if (longest <= max_edge_m * max_edge_m) {
    out->push_back(t);
    if (tags) tags->push_back(tag);
    return;
  }
  LabelledTriangle x = t, y = t;  // both halves keep the winding
  if (longest == ab) {
    x.b = y.a = 0.5 * (t.a + t.b);
  } else if (longest == bc) {
    x.c = y.b = 0.5 * (t.b + t.c);
  } else {
    x.a = y.c = 0.5 * (t.c + t.a);
  }
  SplitLong(x, tag, out, tags, max_edge_m);
  SplitLong(y, tag, out, tags, max_edge_m);
}

void PrepareSurfaces(MeshScene* m) {
  if (m->rooms.empty()) return;
  SurfaceBuilder builder(m);
  for (size_t r = 0; r < m->rooms.size(); ++r) builder.Room(static_cast<int>(r));
  m->floor_from_other_triangles = builder.Reclassify();
}

std::vector<SceneStation> DefaultStations(const MeshScene& m) {
  std::vector<SceneStation> out;
  for (const MeshRoom& room : m.rooms) out.push_back(RoomStation(m, room));
  return out;
}

}  // namespace scan2bim::sim::internal
