#include "internal/plane_noise.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "internal/plane_fit.h"

namespace scan2bim::stages::internal {
namespace {

constexpr double kMadToSigma = 1.482602218505602;  // 1 / Phi^-1(3/4)
constexpr int64_t kTileBias = int64_t(1) << 20;
// The plain MAD of inliers grown within a fixed tolerance t underestimates a
// Gaussian's sigma by 0.74 at sigma = 0.8 t and 0.66 at sigma = t (a Kinect
// wall at 4.5 m against the 3 cm default); the band refinement may raise a
// tile's sigma by at most this factor over it, so that a plane of mixed
// surfaces (a window's frame bars and reveals) cannot widen its band onto
// the wall face next to it.
constexpr double kMaxSigmaGrowth = 1.6;

double Residual(const Plane& p, const Eigen::Vector3f& q) {
  return std::abs(p.normal.dot(q.cast<double>()) - p.offset);
}

// Median of v (reordered).
double Median(std::vector<float>* v) {
  auto mid = v->begin() + v->size() / 2;
  std::nth_element(v->begin(), mid, v->end());
  return *mid;
}

}  // namespace

double TruncatedSigma(double median_abs, double window) {
  if (median_abs <= 0) return 0.0;
  if (!(window > 0) || !std::isfinite(window)) return kMadToSigma * median_abs;
  const double r = median_abs / window;
  // A uniform spread (window << sigma) has r = 1/2: no information left.
  if (r >= 0.49) return window;
  // Find a = window / sigma with P(|x| < median) = P(|x| < window) / 2:
  // h(a) = erf(a r / sqrt 2) - erf(a / sqrt 2) / 2 is < 0 for small a, > 0 for large.
  auto h = [r](double a) { return std::erf(a * r * M_SQRT1_2) - 0.5 * std::erf(a * M_SQRT1_2); };
  double lo = 1e-3, hi = 50.0;
  for (int it = 0; it < 60; ++it) {
    double mid = 0.5 * (lo + hi);
    (h(mid) < 0 ? lo : hi) = mid;
  }
  return window / (0.5 * (lo + hi));
}

PlaneScale::PlaneScale(const Plane& plane, const std::vector<Eigen::Vector3f>& pts,
                       const NoiseParams& np)
    : tile_(np.tile_m),
      base_angle_deg_(np.base_angle_deg),
      max_angle_deg_(np.max_angle_deg),
      normal_radius_m_(np.normal_radius_m) {
  Eigen::Vector3d u, v;
  PlaneAxes(plane.normal, &u, &v);
  u_ = u.cast<float>();
  v_ = v.cast<float>();
  std::vector<int64_t> own;
  for (int32_t i : plane.inliers) own.push_back(Key(pts[i]));
  std::sort(own.begin(), own.end());
  own.erase(std::unique(own.begin(), own.end()), own.end());
  for (int64_t k : own)
    for (int64_t da = -1; da <= 1; ++da)
      for (int64_t db = -1; db <= 1; ++db) reach_.push_back(k + da * (int64_t(1) << 22) + db);
  std::sort(reach_.begin(), reach_.end());
  reach_.erase(std::unique(reach_.begin(), reach_.end()), reach_.end());
}

bool PlaneScale::Reaches(const Eigen::Vector3f& p) const {
  return std::binary_search(reach_.begin(), reach_.end(), Key(p));
}

int64_t PlaneScale::Key(const Eigen::Vector3f& p) const {
  int64_t a = static_cast<int64_t>(std::floor(u_.dot(p) / tile_)) + kTileBias;
  int64_t b = static_cast<int64_t>(std::floor(v_.dot(p) / tile_)) + kTileBias;
  return (a << 22) | b;
}

// Normals of noisy points scatter by about atan(sigma / neighbourhood radius).
float PlaneScale::CosOf(double sigma) const {
  double deg = base_angle_deg_ + std::atan2(sigma, normal_radius_m_) * 180.0 / M_PI;
  return static_cast<float>(std::cos(std::min(deg, max_angle_deg_) * M_PI / 180.0));
}

double PlaneScale::At(const Eigen::Vector3f& p, float* min_cos) const {
  auto it = std::lower_bound(keys_.begin(), keys_.end(), Key(p));
  if (it != keys_.end() && *it == Key(p)) {
    size_t k = it - keys_.begin();
    if (min_cos) *min_cos = cos_[k];
    return sigma_[k];
  }
  if (min_cos) *min_cos = plane_cos_;
  return plane_sigma_;
}

void PlaneScale::Estimate(const Plane& plane, const std::vector<Eigen::Vector3f>& pts,
                          const std::vector<int32_t>& idx, const std::vector<float>& window,
                          const NoiseParams& np, const PlaneScale* limit) {
  struct Item {
    int64_t key;
    float r, w;
    int32_t point;
  };
  std::vector<Item> items;
  items.reserve(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) {
    const Eigen::Vector3f& q = pts[idx[k]];
    float r = static_cast<float>(Residual(plane, q));
    if (r <= window[k]) items.push_back({Key(q), r, window[k], idx[k]});
  }
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return a.key != b.key ? a.key < b.key : a.r < b.r;
  });
  auto clamp = [&](double s) { return std::clamp(s, np.min_sigma_m, np.max_sigma_m); };
  keys_.clear();
  sigma_.clear();
  cos_.clear();
  std::vector<std::pair<float, size_t>> weighted;  // tile sigma, tile points
  std::vector<float> w;
  for (size_t a = 0; a < items.size();) {
    size_t b = a;
    while (b < items.size() && items[b].key == items[a].key) ++b;
    if (b - a >= static_cast<size_t>(np.min_tile_points)) {
      w.clear();
      for (size_t k = a; k < b; ++k) w.push_back(items[k].w);
      const double window_m = Median(&w);
      double s = TruncatedSigma(items[(a + b) / 2].r, window_m);
      if (std::isfinite(window_m)) s = std::min(s, 2.0 * window_m / np.k_sigma);
      if (limit) s = std::min(s, kMaxSigmaGrowth * limit->At(pts[items[a].point]));
      s = clamp(s);
      keys_.push_back(items[a].key);
      sigma_.push_back(static_cast<float>(s));
      weighted.push_back({static_cast<float>(s), b - a});
    }
    a = b;
  }
  max_sigma_ = 0;
  for (float s : sigma_) max_sigma_ = std::max<double>(max_sigma_, s);
  if (!weighted.empty()) {  // point-weighted median of the tiles
    std::sort(weighted.begin(), weighted.end());
    size_t total = 0, acc = 0;
    for (const auto& t : weighted) total += t.second;
    for (const auto& t : weighted) {
      acc += t.second;
      if (2 * acc >= total) {
        plane_sigma_ = t.first;
        break;
      }
    }
  } else if (!items.empty()) {
    std::vector<float> r, ww;
    for (const Item& it : items) {
      r.push_back(it.r);
      ww.push_back(it.w);
    }
    const double window_m = Median(&ww);
    double s = TruncatedSigma(Median(&r), window_m);
    if (std::isfinite(window_m)) s = std::min(s, 2.0 * window_m / np.k_sigma);
    if (limit) s = std::min(s, kMaxSigmaGrowth * limit->plane_sigma());
    plane_sigma_ = clamp(s);
    max_sigma_ = plane_sigma_;
  } else {
    plane_sigma_ = max_sigma_ = np.min_sigma_m;
  }
  for (float s : sigma_) cos_.push_back(CosOf(s));
  plane_cos_ = CosOf(plane_sigma_);
}

std::vector<int32_t> PlaneBand(const WorkingCloud& cloud, const Plane& plane,
                               const PlaneScale& scale, const NoiseParams& np,
                               std::vector<int32_t>* stamp, int32_t mark) {
  std::vector<int32_t> band;
  std::vector<int32_t> queue(plane.inliers.begin(), plane.inliers.end());
  for (int32_t i : queue) (*stamp)[i] = mark;
  const Eigen::Vector3f n = plane.normal.cast<float>();
  for (size_t head = 0; head < queue.size(); ++head) {
    const int32_t i = queue[head];
    if (head < plane.inliers.size()) {
      // Inliers join the band when inside it (they seed the search anyway).
      if (Residual(plane, cloud.points[i]) <= np.k_sigma * scale.At(cloud.points[i]))
        band.push_back(i);
    } else {
      band.push_back(i);
    }
    for (uint32_t e = cloud.neighbor_offsets[i]; e < cloud.neighbor_offsets[i + 1]; ++e) {
      const int32_t j = cloud.neighbors[e];
      if ((*stamp)[j] == mark) continue;
      (*stamp)[j] = mark;
      if (!scale.Reaches(cloud.points[j])) continue;
      float min_cos;
      const double sigma = scale.At(cloud.points[j], &min_cos);
      if (Residual(plane, cloud.points[j]) > np.k_sigma * sigma) continue;
      if (std::abs(n.dot(cloud.normals[j])) < min_cos) continue;
      queue.push_back(j);
    }
  }
  return band;
}

std::vector<PlaneScale> EstimatePlaneScales(const WorkingCloud& cloud,
                                            const std::vector<Plane>& planes,
                                            const NoiseParams& np) {
  std::vector<PlaneScale> scales(planes.size());
  auto one = [&](const Plane& p, std::vector<int32_t>* stamp, int32_t* mark) {
    PlaneScale s(p, cloud.points, np);
    s.Estimate(p, cloud.points, p.inliers,
               std::vector<float>(p.inliers.size(), std::numeric_limits<float>::infinity()), np);
    const PlaneScale first = s;
    for (int it = 0; it < np.iterations; ++it) {
      std::vector<int32_t> band = PlaneBand(cloud, p, s, np, stamp, (*mark)++);
      std::vector<float> window(band.size());
      for (size_t k = 0; k < band.size(); ++k)
        window[k] = static_cast<float>(np.k_sigma * s.At(cloud.points[band[k]]));
      s.Estimate(p, cloud.points, band, window, np, &first);
    }
    return s;
  };
  // Planes are independent: worker t takes every n-th one (the large ones
  // come first), each with its own visit marks; no result depends on the split.
  const size_t n_threads = std::min<size_t>(std::max<size_t>(1, planes.size()),
                                            std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (size_t t = 0; t < n_threads; ++t)
    pool.emplace_back([&, t] {
      std::vector<int32_t> stamp(cloud.size(), -1);
      int32_t mark = 0;
      for (size_t k = t; k < planes.size(); k += n_threads)
        scales[k] = one(planes[k], &stamp, &mark);
    });
  for (auto& th : pool) th.join();
  return scales;
}

size_t AssignByScale(const WorkingCloud& cloud, const std::vector<PlaneScale>& scales,
                     const NoiseParams& np, std::vector<Plane>* planes) {
  std::vector<int32_t> owner(cloud.size(), -1);
  for (size_t k = 0; k < planes->size(); ++k)
    for (int32_t i : (*planes)[k].inliers) owner[i] = static_cast<int32_t>(k);
  std::vector<float> best(cloud.size(), std::numeric_limits<float>::infinity());
  std::vector<int32_t> best_plane(cloud.size(), -1);
  std::vector<int32_t> stamp(cloud.size(), -1);
  for (size_t k = 0; k < planes->size(); ++k) {
    const Plane& p = (*planes)[k];
    for (int32_t j : PlaneBand(cloud, p, scales[k], np, &stamp, static_cast<int32_t>(k))) {
      if (owner[j] >= 0) continue;
      float s = static_cast<float>(Residual(p, cloud.points[j]) / scales[k].At(cloud.points[j]));
      if (s < best[j]) {
        best[j] = s;
        best_plane[j] = static_cast<int32_t>(k);
      }
    }
  }
  size_t assigned = 0;
  for (Plane& p : *planes) p.band.clear();
  for (size_t j = 0; j < cloud.size(); ++j) {  // ascending: each band is sorted
    if (best_plane[j] < 0) continue;
    (*planes)[best_plane[j]].band.push_back(static_cast<int32_t>(j));
    ++assigned;
  }
  return assigned;
}

double ShareInBand(const WorkingCloud& cloud, const Plane& a, const PlaneScale& sa, const Plane& b,
                   const NoiseParams& np) {
  if (b.inliers.empty()) return 0.0;
  const size_t step = std::max<size_t>(1, b.inliers.size() / 400);
  size_t in = 0, tested = 0;
  for (size_t k = 0; k < b.inliers.size(); k += step, ++tested) {
    const Eigen::Vector3f& q = cloud.points[b.inliers[k]];
    in += Residual(a, q) <= np.k_sigma * sa.At(q);
  }
  return static_cast<double>(in) / static_cast<double>(tested);
}

}  // namespace scan2bim::stages::internal
