// Stage "classify", cut-top rule: where no ceiling was seen over it, a wall
// may stop where the data stops (the top of a depth camera's view, a cloud
// cropped in height), not where the wall does. The fallback ceiling level (a
// height quantile of the whole scan, or floor + min_room_height_m) does not
// know that: a camera's view reaches higher on the far wall than on a side
// wall close to it. What tells a cut top from a free one (a cabinet front, a
// low partition, a door leaf under its lintel) is what the sensor saw just
// over it: over a free top its rays go on to the wall behind or the room
// beyond; over a cut top it saw nothing in that direction. Without origins
// (real or virtual) the rule stays out: the fallback's height quantile is
// already the cloud's own top there. Not told apart: a surface standing on
// the floor whose top is beyond the view too (an open door leaf, a wardrobe
// hiding the wall behind it) is taken as a wall.
#include "internal/classify_cut_tops.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "scan2bim/core/log.h"
#include "scan2bim/core/math.h"

namespace scan2bim::stages::internal {
namespace {

// A plane's top profile: its highest inlier in each bin of this width along it.
constexpr double kProfileBinM = 0.25;
// Lines of sight grouped by azimuth around their origin, in bins of this
// width (a 2 cm voxel at 2.5 m); a top point looks in its bin and both neighbours.
constexpr double kAzimuthBinDeg = 0.5;
// Points over a top count when no more than this nearer to the sensor than
// it: a lintel in front of a recessed door leaf does, a monitor between the
// sensor and the wall does not.
constexpr double kMaxFrontM = 1.0;
// A plane's top is cut when at least this share of its profile points is.
constexpr double kMinCutShare = 0.5;
// ... and at least this many profile points have a known origin.
constexpr size_t kMinProfilePoints = 2;

struct Sight {
  float range;  // horizontal distance from the origin (metres)
  float slope;  // height above the origin / range
};

// Every point as seen from each of its origins (virtual origins: every view
// that sees it), grouped by origin and azimuth bin: each origin's sights in
// one run of a flat vector, sorted by bin.
class SightIndex {
 public:
  explicit SightIndex(const WorkingCloud& cloud);
  // Whether origin o saw anything beyond `clear_m` over point q (at q's
  // range; farther points by their slope, nearer ones within kMaxFrontM).
  bool SeenOver(int o, const Eigen::Vector3f& q, double clear_m) const;

 private:
  struct Entry {
    Sight sight;
    int32_t bin;
  };
  static bool ByBin(const Entry& a, const Entry& b) { return a.bin < b.bin; }

  int Bin(const Eigen::Vector3f& d) const {
    const double a = std::atan2(d.y(), d.x()) + kPi;  // [0, 2 pi]
    return std::min(bins_ - 1, static_cast<int>(a / (2 * kPi) * bins_));
  }
  // Calls f(origin, point - origin, horizontal range) for every point seen
  // from an origin, but those straight over it.
  template <class F>
  void ForEachSight(F&& f) const;

  const WorkingCloud& cloud_;
  int bins_;
  std::vector<size_t> start_;  // origin o's sights: entries_[start_[o], start_[o + 1])
  std::vector<Entry> entries_;
};

template <class F>
void SightIndex::ForEachSight(F&& f) const {
  const WorkingCloud& cloud = cloud_;
  const bool views = cloud.virtual_origins && cloud.view_offsets.size() == cloud.size() + 1;
  auto add = [&](int o, const Eigen::Vector3f& q) {
    const Eigen::Vector3f d = q - cloud.sensor_origins[o];
    const float range = std::hypot(d.x(), d.y());
    if (range < 1e-3f) return;
    f(o, d, range);
  };
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (views) {
      for (uint32_t k = cloud.view_offsets[i]; k < cloud.view_offsets[i + 1]; ++k)
        add(cloud.views[k], cloud.points[i]);
    } else if (cloud.origin_index[i] >= 0) {
      add(cloud.origin_index[i], cloud.points[i]);
    }
  }
}

SightIndex::SightIndex(const WorkingCloud& cloud)
    : cloud_(cloud),
      bins_(static_cast<int>(std::lround(360.0 / kAzimuthBinDeg))),
      start_(cloud.sensor_origins.size() + 1, 0) {
  // Two passes, counting then filling: each origin's run is laid out once,
  // without growing per-key containers.
  ForEachSight([&](int o, const Eigen::Vector3f&, float) { ++start_[o + 1]; });
  for (size_t o = 1; o < start_.size(); ++o) start_[o] += start_[o - 1];
  entries_.resize(start_.back());
  std::vector<size_t> next(start_.begin(), start_.end() - 1);
  ForEachSight([&](int o, const Eigen::Vector3f& d, float range) {
    entries_[next[o]++] = {{range, d.z() / range}, Bin(d)};
  });
  for (size_t o = 0; o + 1 < start_.size(); ++o)
    std::sort(entries_.begin() + start_[o], entries_.begin() + start_[o + 1], ByBin);
}

bool SightIndex::SeenOver(int o, const Eigen::Vector3f& q, double clear_m) const {
  const Eigen::Vector3f d = q - cloud_.sensor_origins[o];
  const double range = std::hypot(d.x(), d.y());
  if (range < 1e-3) return true;  // straight over the sensor: no direction to judge
  const double need = (d.z() + clear_m) / range;
  const int b = Bin(d);
  const auto first = entries_.begin() + start_[o], last = entries_.begin() + start_[o + 1];
  for (int db = -1; db <= 1; ++db) {
    const Entry key{{}, (b + db + bins_) % bins_};
    const auto [lo, hi] = std::equal_range(first, last, key, ByBin);
    for (auto it = lo; it != hi; ++it)
      if (it->sight.range >= range - kMaxFrontM && it->sight.slope > need) return true;
  }
  return false;
}

// The highest inlier of each kProfileBinM bin along the plane.
std::vector<int32_t> TopProfile(const WorkingCloud& cloud, const Plane& p) {
  const Eigen::Vector2d n = p.normal.head<2>().normalized();
  const Eigen::Vector2d t(-n.y(), n.x());
  std::map<int64_t, int32_t> top;
  for (int32_t i : p.inliers) {
    const Eigen::Vector3f& q = cloud.points[i];
    const auto bin =
        static_cast<int64_t>(std::floor(t.dot(q.head<2>().cast<double>()) / kProfileBinM));
    auto [it, added] = top.emplace(bin, i);
    if (!added && q.z() > cloud.points[it->second].z()) it->second = i;
  }
  std::vector<int32_t> out;
  for (const auto& [bin, i] : top) out.push_back(i);
  return out;
}

}  // namespace

void PromoteCutTopWalls(const WorkingCloud& cloud, const ClassifyOptions& o,
                        const std::vector<int>& candidates, std::vector<Plane>* planes,
                        std::vector<int>* wall_ids) {
  if (candidates.empty() || cloud.origin_index.size() != cloud.size()) return;
  const SightIndex sights(cloud);
  for (int id : candidates) {
    Plane& p = (*planes)[id];
    size_t known = 0, cut = 0;
    for (int32_t i : TopProfile(cloud, p)) {
      const int32_t origin = cloud.origin_index[i];
      if (origin < 0) continue;
      ++known;
      cut += !sights.SeenOver(origin, cloud.points[i], o.contact_m);
    }
    char buf[128];
    std::snprintf(buf, sizeof buf, "classify: plane %d: nothing seen over %zu of %zu top points",
                  id, cut, known);
    LogVerbose(buf);
    if (known < kMinProfilePoints || double(cut) < kMinCutShare * double(known)) continue;
    p.cls = PointClass::kWall;
    p.reason = "vertical, from the floor up to where the data ends (no ceiling seen over it)";
    wall_ids->push_back(id);
  }
}

}  // namespace scan2bim::stages::internal
