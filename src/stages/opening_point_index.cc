// The openings stage's point index (see internal/openings_point_index.h).
#include <algorithm>
#include <cmath>

#include "internal/openings_point_index.h"

namespace scan2bim::stages::internal {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Direction bins of 3 degrees: a wall a few metres from an origin spans tens.
constexpr double kBinRad = 3.0 * kPi / 180.0;
constexpr int kAzBins = 120, kElBins = 60, kBins = kAzBins * kElBins;
// More origins than this many bins allow (1111 at 3 degrees) and every ray
// is a candidate: the bin offsets would outweigh the points.
constexpr size_t kMaxOriginBins = 8000000;
// Grid cell of the near-face query, widened until the grid has at most
// kMaxCells (a few outliers far away must not blow it up).
constexpr double kGridCellM = 0.5;
constexpr double kMaxCells = 4e6;
// Slack of the bounds (metres): they only need to hold, and it covers the
// rounding of the raster's cell test and of the ray's crossing point.
constexpr double kSlackM = 0.01;
// Walls whose normal is this close to vertical are not indexed (every point).
constexpr double kMinHorizontal = 0.1;
constexpr uint32_t kNone = 0xffffffffu;

Eigen::Vector3d D(const Eigen::Vector3f& p) { return p.cast<double>(); }

int AzBin(double az) {
  return std::clamp(static_cast<int>(std::floor((az + kPi) / kBinRad)), 0, kAzBins - 1);
}
int ElBin(double el) {
  return std::clamp(static_cast<int>(std::floor((el + 0.5 * kPi) / kBinRad)), 0, kElBins - 1);
}

// CSR of the entries e with key[e] != kNone, by key; ascending within a key.
void Fill(const std::vector<uint32_t>& key, size_t n_keys, std::vector<uint32_t>* first,
          std::vector<uint32_t>* entries) {
  first->assign(n_keys + 1, 0);
  for (uint32_t k : key)
    if (k != kNone) ++(*first)[k + 1];
  for (size_t k = 0; k < n_keys; ++k) (*first)[k + 1] += (*first)[k];
  entries->resize(first->back());
  std::vector<uint32_t> at(first->begin(), first->end() - 1);
  for (size_t e = 0; e < key.size(); ++e)
    if (key[e] != kNone) (*entries)[at[key[e]]++] = static_cast<uint32_t>(e);
}

}  // namespace

int RasterPointIndex::Bin(const Eigen::Vector3d& d) {
  return ElBin(std::atan2(d.z(), std::hypot(d.x(), d.y()))) * kAzBins +
         AzBin(std::atan2(d.y(), d.x()));
}

RasterPointIndex::RasterPointIndex(const WorkingCloud& cloud) : cloud_(cloud) {
  const size_t n = cloud.size();
  if (n == 0) return;
  Eigen::Vector3d lo = D(cloud.points[0]), hi = lo;
  for (const Eigen::Vector3f& p : cloud.points) {
    lo = lo.cwiseMin(D(p));
    hi = hi.cwiseMax(D(p));
  }
  auto cells = [&](double c) {
    double total = 1;
    for (int a = 0; a < 3; ++a) total *= std::floor((hi[a] - lo[a]) / c) + 1;
    return total;
  };
  cell_m_ = kGridCellM;
  while (cells(cell_m_) > kMaxCells) cell_m_ *= 1.5;
  lo_ = lo;
  for (int a = 0; a < 3; ++a)
    dims_[a] = static_cast<int>(std::floor((hi[a] - lo[a]) / cell_m_)) + 1;
  std::vector<uint32_t> key(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d g = (D(cloud.points[i]) - lo_) / cell_m_;
    int c[3];
    for (int a = 0; a < 3; ++a) c[a] = std::clamp(static_cast<int>(g[a]), 0, dims_[a] - 1);
    key[i] = static_cast<uint32_t>((size_t(c[2]) * dims_[1] + c[1]) * dims_[0] + c[0]);
  }
  Fill(key, size_t(dims_[0]) * dims_[1] * dims_[2], &grid_.first, &grid_.entries);

  const size_t n_org = cloud.sensor_origins.size();
  rays_all_ = n_org * kBins > kMaxOriginBins;
  if (n_org == 0 || rays_all_) return;
  if (!cloud.origin_index.empty()) {
    key.assign(n, kNone);
    for (size_t i = 0; i < n; ++i) {
      const int32_t oi = cloud.origin_index[i];
      if (oi < 0) continue;
      const Eigen::Vector3d d = D(cloud.points[i]) - D(cloud.sensor_origins[oi]);
      key[i] = static_cast<uint32_t>(size_t(oi) * kBins + Bin(d));
      max_range2_ = std::max(max_range2_, d.squaredNorm());
    }
    Fill(key, n_org * kBins, &own_.first, &own_.entries);
  }
  if (!cloud.view_offsets.empty()) {
    key.assign(cloud.views.size(), kNone);
    for (size_t i = 0; i < n; ++i)
      for (uint32_t k = cloud.view_offsets[i] + 1; k < cloud.view_offsets[i + 1]; ++k) {
        const int32_t oi = cloud.views[k];
        key[k] = static_cast<uint32_t>(size_t(oi) * kBins +
                                       Bin(D(cloud.points[i]) - D(cloud.sensor_origins[oi])));
      }
    Fill(key, n_org * kBins, &views_.first, &views_.entries);
  }
}

// Calls emit(bin) for every direction bin from origin oi that a ray through
// the face area can fall in (and one bin more around them): the face area
// lies within [s0, s1] x [u0, u1] in plan (s = n . xy) and [v0, v1] in z.
template <class Emit>
void RasterPointIndex::ConeBins(const Plane& w, const FaceRect& f, size_t oi, Emit emit) const {
  const Eigen::Vector3d o = D(cloud_.sensor_origins[oi]);
  const double len = Eigen::Vector2d(w.normal.x(), w.normal.y()).norm();
  const double sa = (w.offset - w.normal.z() * f.v0) / len;
  const double sb = (w.offset - w.normal.z() * f.v1) / len;
  const double s[2] = {std::min(sa, sb) - kSlackM, std::max(sa, sb) + kSlackM};
  const double u[2] = {f.u0 - kSlackM, f.u1 + kSlackM};
  const double so = f.n.dot(o.head<2>()), uo = f.t.dot(o.head<2>());
  const double rho_min =
      std::hypot(std::max({0.0, s[0] - so, so - s[1]}), std::max({0.0, u[0] - uo, uo - u[1]}));
  double rho_max = 0, az_ref = 0, lo = 0, hi = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const Eigen::Vector2d c = f.n * s[a] + f.t * u[b] - o.head<2>();
      rho_max = std::max(rho_max, c.norm());
      const double az = std::atan2(c.y(), c.x());
      if (a == 0 && b == 0) az_ref = az;
      const double rel = std::remainder(az - az_ref, 2 * kPi);
      lo = std::min(lo, rel);
      hi = std::max(hi, rel);
    }
  // An origin over the face area in plan sees it in every azimuth.
  int az0 = 0, az1 = kAzBins - 1;
  if (rho_min > 0) {
    const int b0 = static_cast<int>(std::floor((az_ref + lo + kPi) / kBinRad)) - 1;
    const int b1 = static_cast<int>(std::floor((az_ref + hi + kPi) / kBinRad)) + 1;
    if (b1 - b0 + 1 < kAzBins) az0 = b0, az1 = b1;
  }
  const double top = f.v1 + kSlackM - o.z(), bottom = f.v0 - kSlackM - o.z();
  const int e0 = std::max(0, ElBin(std::atan2(bottom, bottom < 0 ? rho_min : rho_max)) - 1);
  const int e1 = std::min(kElBins - 1, ElBin(std::atan2(top, top > 0 ? rho_min : rho_max)) + 1);
  for (int e = e0; e <= e1; ++e)
    for (int a = az0; a <= az1; ++a) emit(e * kAzBins + (a % kAzBins + kAzBins) % kAzBins);
}

void RasterPointIndex::NearFace(const Plane& w, const FaceRect& f, double depth_m,
                                std::vector<int32_t>* points) const {
  const double len = Eigen::Vector2d(w.normal.x(), w.normal.y()).norm();
  const double za = w.normal.z() * f.v0, zb = w.normal.z() * f.v1;
  const double s[2] = {(w.offset - depth_m - std::max(za, zb)) / len - kSlackM,
                       (w.offset + depth_m - std::min(za, zb)) / len + kSlackM};
  const double u[2] = {f.u0 - kSlackM, f.u1 + kSlackM};
  Eigen::Vector3d lo(s[0], 0, f.v0 - kSlackM), hi(s[0], 0, f.v1 + kSlackM);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const Eigen::Vector2d c = f.n * s[a] + f.t * u[b];
      if (a == 0 && b == 0) lo.head<2>() = hi.head<2>() = c;
      lo.head<2>() = lo.head<2>().cwiseMin(c);
      hi.head<2>() = hi.head<2>().cwiseMax(c);
    }
  int c0[3], c1[3];
  for (int a = 0; a < 3; ++a) {
    c0[a] = static_cast<int>(std::floor((lo[a] - lo_[a]) / cell_m_));
    c1[a] = static_cast<int>(std::floor((hi[a] - lo_[a]) / cell_m_));
    if (c1[a] < 0 || c0[a] >= dims_[a]) return;
    c0[a] = std::max(c0[a], 0);
    c1[a] = std::min(c1[a], dims_[a] - 1);
  }
  for (int z = c0[2]; z <= c1[2]; ++z)
    for (int y = c0[1]; y <= c1[1]; ++y) {
      const size_t row = (size_t(z) * dims_[1] + y) * dims_[0];
      for (uint32_t e = grid_.first[row + c0[0]]; e < grid_.first[row + c1[0] + 1]; ++e)
        points->push_back(static_cast<int32_t>(grid_.entries[e]));
    }
}

void RasterPointIndex::OwnCandidates(const Plane& w, const FaceRect& f, double depth_m,
                                     double min_origin_m, std::vector<int32_t>* points) const {
  points->clear();
  const size_t n = cloud_.size();
  const bool has_origins = !cloud_.origin_index.empty() && !cloud_.sensor_origins.empty();
  if (Eigen::Vector2d(w.normal.x(), w.normal.y()).norm() < kMinHorizontal ||
      (rays_all_ && has_origins)) {
    for (size_t i = 0; i < n; ++i) points->push_back(static_cast<int32_t>(i));
    return;
  }
  NearFace(w, f, depth_m, points);
  if (!own_.first.empty())
    for (size_t oi = 0; oi < cloud_.sensor_origins.size(); ++oi) {
      if (std::abs(w.Distance(D(cloud_.sensor_origins[oi]))) < min_origin_m) continue;
      ConeBins(w, f, oi, [&](int bin) {
        const size_t key = oi * kBins + size_t(bin);
        for (uint32_t e = own_.first[key]; e < own_.first[key + 1]; ++e)
          points->push_back(static_cast<int32_t>(own_.entries[e]));
      });
    }
  std::sort(points->begin(), points->end());
  points->erase(std::unique(points->begin(), points->end()), points->end());
}

void RasterPointIndex::ViewCandidates(const Plane& w, const FaceRect& f, double min_origin_m,
                                      std::vector<uint32_t>* slots) const {
  slots->clear();
  if (cloud_.view_offsets.empty()) return;
  if (Eigen::Vector2d(w.normal.x(), w.normal.y()).norm() < kMinHorizontal || rays_all_) {
    for (size_t i = 0; i < cloud_.size(); ++i)
      for (uint32_t k = cloud_.view_offsets[i] + 1; k < cloud_.view_offsets[i + 1]; ++k)
        slots->push_back(k);
    return;
  }
  for (size_t oi = 0; oi < cloud_.sensor_origins.size(); ++oi) {
    if (std::abs(w.Distance(D(cloud_.sensor_origins[oi]))) < min_origin_m) continue;
    ConeBins(w, f, oi, [&](int bin) {
      const size_t key = oi * kBins + size_t(bin);
      slots->insert(slots->end(), views_.entries.begin() + views_.first[key],
                    views_.entries.begin() + views_.first[key + 1]);
    });
  }
  std::sort(slots->begin(), slots->end());
}

}  // namespace scan2bim::stages::internal
