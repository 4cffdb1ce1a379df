#include "internal/wall_side.h"

#include "internal/model_walls.h"

namespace scan2bim::stages::internal {
namespace {

// Origin votes: a face whose points were seen from both sides this evenly
// (a thin partition, a merge of two faces) is left to the other evidence.
constexpr int kMinOriginVotes = 10;
constexpr double kOriginMajority = 0.8;
// Strip counts: fewer points than this on both sides together, or a share
// of the larger side below kPointMajority, decide nothing.
constexpr int kMinStripPoints = 20;
constexpr double kPointMajority = 0.6;
// Points closer to the face than this belong to it (noise, the corner with
// the floor) and tell no side.
constexpr double kFaceClearance = 0.05;
// The strip stops this short of the face's ends (at most a quarter of the
// face): the walls met at a corner run through both sides there.
constexpr double kEndMargin = 0.3;

}  // namespace

PointGrid2::PointGrid2(const WorkingCloud& cloud, double cell_m) : cell_(cell_m) {
  sorted_.reserve(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    sorted_.emplace_back(PlanCellKey(cloud.points[i], cell_), int32_t(i));
  }
  std::sort(sorted_.begin(), sorted_.end());
}

// Grid cell of the point index: a few points per cell in a strip query.
constexpr double kGridCell = 0.25;

WallContext::WallContext(const WorkingCloud& c, const std::vector<Plane>& planes)
    : cloud(c), grid(c, kGridCell), wall_point(c.size(), 0), centre(Eigen::Vector2d::Zero()) {
  for (const Plane& p : planes)
    if (p.cls == PointClass::kWall)
      for (int32_t i : p.inliers) wall_point[i] = 1;
  for (const auto& p : c.points) centre += p.head<2>().cast<double>();
  if (c.size() > 0) centre /= double(c.size());
  if (c.origin_index.size() == c.size())
    for (int32_t oi : c.origin_index) has_origins = has_origins || oi >= 0;
}

SeenSide DecideSeenSide(const WorkingCloud& cloud, const PointGrid2& grid,
                        const std::vector<int32_t>& own, const std::vector<char>& wall,
                        const FaceLine& f, const Eigen::Vector2d& centre, const ModelOptions& o) {
  // The sensors that saw the face stand on its free side.
  int plus = 0, minus = 0;
  if (cloud.origin_index.size() == cloud.size()) {
    for (int32_t i : own) {
      const int32_t oi = cloud.origin_index[i];
      if (oi < 0 || oi >= int32_t(cloud.sensor_origins.size())) continue;
      const double side = f.n.dot(cloud.sensor_origins[oi].head<2>().cast<double>()) - f.d;
      (side > 0 ? plus : minus)++;
    }
  }
  auto decide = [&](int min_total, double majority, SideSource source) {
    const int total = plus + minus;
    if (total < min_total) return SeenSide();
    if (plus >= majority * total) return SeenSide{1, source, double(plus) / total};
    if (minus >= majority * total) return SeenSide{-1, source, double(minus) / total};
    return SeenSide();
  };
  SeenSide seen = decide(kMinOriginVotes, kOriginMajority, SideSource::kOrigins);
  if (seen.sign != 0) return seen;
  // The room's points (floor, ceiling, furniture, the walls met) lie in front
  // of the face; behind it the wall's body, then nothing or the next room.
  const double margin = std::min(kEndMargin, 0.25 * (f.s1 - f.s0));
  const double a = f.s0 + margin, b = f.s1 - margin, band = o.wall_side_band_m;
  plus = minus = 0;
  if (b > a) {
    Eigen::Vector2d lo = f.d * f.n + a * f.t, hi = lo;
    for (double s : {a, b})
      for (double r : {-band, band}) {
        const Eigen::Vector2d q = (f.d + r) * f.n + s * f.t;
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
      }
    grid.ForEachIn(lo, hi, [&](int32_t i) {
      if (wall[i]) return;
      const Eigen::Vector3d p = cloud.points[i].cast<double>();
      if (p.z() < f.bottom - kFaceClearance || p.z() > f.top + kFaceClearance) return;
      const double s = f.t.dot(p.head<2>()), r = f.n.dot(p.head<2>()) - f.d;
      if (s < a || s > b || std::abs(r) < kFaceClearance || std::abs(r) > band) return;
      (r > 0 ? plus : minus)++;
    });
  }
  seen = decide(kMinStripPoints, kPointMajority, SideSource::kPoints);
  if (seen.sign != 0) return seen;
  // Last resort: rooms lie towards the building's centre.
  const double c = f.n.dot(centre) - f.d;
  if (c != 0) return {c > 0 ? 1 : -1, SideSource::kCentre, 0.0};
  return {};
}

}  // namespace scan2bim::stages::internal
