#include "scan2bim/stages/sensor_origins.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scan2bim/core/error.h"
#include "scan2bim/core/options.h"

namespace scan2bim {

void OriginCheckOptions::Check() const { CheckOptionRanges("frame", *this); }

namespace {

// Index of the origin point i was seen from (-1: none).
int32_t OriginOf(const PointCloud& c, size_t i) {
  const Eigen::Vector3f* o = c.OriginOf(i);
  return o ? static_cast<int32_t>(o - c.sensor_origins.data()) : -1;
}

}  // namespace

OriginCheck CheckSensorOrigins(const PointCloud& cloud, const OriginCheckOptions& o) {
  o.Check();
  const size_t n_origins = cloud.sensor_origins.size();
  OriginCheck r;
  r.hidden_ratio.assign(n_origins, 0.0);
  r.keep.assign(n_origins, 1);
  if (n_origins == 0) return r;
  // Points of each origin (counting sort), then per origin two passes over a
  // dense direction grid: nearest range per bin, then the points well behind it.
  std::vector<size_t> start(n_origins + 1, 0);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const int32_t k = OriginOf(cloud, i);
    if (k >= 0) ++start[k + 1];
  }
  for (size_t k = 0; k < n_origins; ++k) start[k + 1] += start[k];
  std::vector<size_t> order(start.back()), fill(start.begin(), start.end() - 1);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const int32_t k = OriginOf(cloud, i);
    if (k >= 0) order[fill[k]++] = i;
  }
  const int n_az = static_cast<int>(std::ceil(360.0 / o.origin_bin_deg));
  const int n_el = static_cast<int>(std::ceil(180.0 / o.origin_bin_deg));
  std::vector<float> nearest;
  std::vector<int32_t> bin;
  for (size_t k = 0; k < n_origins; ++k) {
    const size_t m = start[k + 1] - start[k];
    if (m < 1000) continue;  // too few to judge
    nearest.assign(static_cast<size_t>(n_az) * n_el, 1e30f);
    bin.assign(m, -1);
    std::vector<float> range(m);
    const Eigen::Vector3f org = cloud.sensor_origins[k];
    for (size_t j = 0; j < m; ++j) {
      const Eigen::Vector3f d = cloud.points[order[start[k] + j]] - org;
      const float rr = d.norm();
      if (!(rr > 1e-3f)) continue;
      const double az = std::atan2(d.y(), d.x()) * 180.0 / M_PI + 180.0;
      const double el = std::asin(std::clamp(d.z() / rr, -1.f, 1.f)) * 180.0 / M_PI + 90.0;
      const int ia = std::min(n_az - 1, static_cast<int>(az / o.origin_bin_deg));
      const int ie = std::min(n_el - 1, static_cast<int>(el / o.origin_bin_deg));
      bin[j] = ie * n_az + ia;
      range[j] = rr;
      nearest[bin[j]] = std::min(nearest[bin[j]], rr);
    }
    // "Well behind": beyond the mixed ranges of a depth edge inside one bin
    // (a bin of 0.5 degrees spans a few cm of range on surfaces seen at a slant).
    constexpr float kEdgeRangeFactor = 1.2f, kEdgeRangeMargin = 0.2f;
    size_t hidden = 0, counted = 0;
    for (size_t j = 0; j < m; ++j) {
      if (bin[j] < 0) continue;
      ++counted;
      hidden += range[j] > kEdgeRangeFactor * nearest[bin[j]] + kEdgeRangeMargin;
    }
    r.hidden_ratio[k] = counted ? double(hidden) / counted : 0.0;
    if (r.hidden_ratio[k] > o.origin_max_hidden_ratio) r.keep[k] = 0;
  }
  size_t dropped = 0;
  for (char c : r.keep) dropped += !c;
  if (dropped) {
    char buf[200];
    std::snprintf(buf, sizeof(buf),
                  "%zu of %zu sensor origins dropped: up to %.0f%% of their points lie behind "
                  "nearer ones (not seen from there; a merged cloud?)",
                  dropped, n_origins,
                  100 * *std::max_element(r.hidden_ratio.begin(), r.hidden_ratio.end()));
    r.reason = buf;
  }
  return r;
}

PointCloud DropSensorOrigins(const PointCloud& cloud, const OriginCheck& check) {
  PointCloud out = cloud;
  std::vector<int32_t> remap(cloud.sensor_origins.size(), -1);
  out.sensor_origins.clear();
  for (size_t k = 0; k < cloud.sensor_origins.size(); ++k)
    if (check.keep[k]) {
      remap[k] = static_cast<int32_t>(out.sensor_origins.size());
      out.sensor_origins.push_back(cloud.sensor_origins[k]);
    }
  if (out.sensor_origins.empty()) {
    out.origin_index.clear();
    return out;
  }
  out.origin_index.resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const int32_t k = OriginOf(cloud, i);
    out.origin_index[i] = k >= 0 ? remap[k] : -1;
  }
  return out;
}

}  // namespace scan2bim
