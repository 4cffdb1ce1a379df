#include "internal/icp.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

#include "scan2bim/core/math.h"

namespace scan2bim::registration::internal {
namespace {

Eigen::Matrix4d Rt(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = t;
  return T;
}

double RobustWeight(const std::string& kind, double r, double k) {
  const double a = std::abs(r);
  if (kind == "tukey") {
    if (a >= k) return 0.0;
    const double u = 1.0 - (r / k) * (r / k);
    return u * u;
  }
  return a <= k ? 1.0 : k / a;  // huber
}

}  // namespace

IcpTarget::IcpTarget(std::vector<Eigen::Vector3f> p) : points(std::move(p)) {
  tree = std::make_unique<KdTree>(points);
  normals = EstimateNormals(points, *tree, 12);
}

IcpSource::IcpSource(std::vector<Eigen::Vector3f> p) : points(std::move(p)) {
  const KdTree tree(points);
  const std::vector<Eigen::Vector3f> n = EstimateNormals(points, tree, 12);
  vertical.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    vertical[i] = std::abs(n[i].z()) < 0.5f;  // within 30 degrees of vertical
    n_vertical += vertical[i];
  }
}

void Measure(const IcpSource& src, const IcpTarget& tgt, double overlap_dist, IcpResult* res) {
  const Eigen::Matrix3f R = res->T.topLeftCorner<3, 3>().cast<float>();
  const Eigen::Vector3f t = res->T.topRightCorner<3, 1>().cast<float>();
  size_t n = 0, nv = 0;
  double sum = 0;
  for (size_t i = 0; i < src.points.size(); ++i) {
    const Eigen::Vector3f q = R * src.points[i] + t;
    float d2;
    const int j = tgt.tree->Nearest(q, static_cast<float>(overlap_dist), &d2);
    if (j < 0) continue;
    const double r = tgt.normals[j].dot(q - tgt.points[j]);
    sum += r * r;
    ++n;
    nv += src.vertical[i];
  }
  const size_t total = src.points.size();
  res->overlap_all = total ? static_cast<double>(n) / total : 0.0;
  res->overlap = src.n_vertical >= total / 10 && src.n_vertical > 0
                     ? static_cast<double>(nv) / src.n_vertical
                     : res->overlap_all;
  res->rms_m = n ? std::sqrt(sum / n) : 0.0;
}

IcpResult RunIcp(const IcpSource& src, const IcpTarget& tgt, const Eigen::Matrix4d& init,
                 const RegistrationOptions& o, int max_iterations) {
  IcpResult res;
  res.T = init;
  double dist = o.icp_start_dist_m;
  const int dof = o.vertical ? 4 : 6;
  for (int it = 0; it < max_iterations; ++it) {
    const Eigen::Matrix3d R = res.T.topLeftCorner<3, 3>();
    const Eigen::Vector3d t = res.T.topRightCorner<3, 1>();
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    const double k = std::max(o.robust_k_m, dist / 3);
    double sum_r2 = 0;
    size_t n = 0;
    for (const auto& p : src.points) {
      const Eigen::Vector3d q = R * p.cast<double>() + t;
      float d2;
      const int j = tgt.tree->Nearest(q.cast<float>(), static_cast<float>(dist), &d2);
      if (j < 0) continue;
      const Eigen::Vector3d nrm = tgt.normals[j].cast<double>();
      const double r = nrm.dot(q - tgt.points[j].cast<double>());
      const double w = RobustWeight(o.robust, r, k);
      if (w <= 0) continue;
      // Linearised about the current pose: r + (q x n) . omega + n . dt.
      Eigen::Matrix<double, 6, 1> J;
      J.head<3>() = q.cross(nrm);
      J.tail<3>() = nrm;
      if (o.vertical) J.head<2>().setZero();
      A += w * J * J.transpose();
      b -= w * r * J;
      sum_r2 += r * r;
      ++n;
    }
    res.iterations = it + 1;
    if (n < 10) break;
    // Damping keeps degenerate directions (a corridor's length) in place.
    A.diagonal().array() += 1e-6 * A.trace() / dof;
    if (o.vertical) A(0, 0) = A(1, 1) = 1.0;
    const Eigen::Matrix<double, 6, 1> x = A.ldlt().solve(b);
    const Eigen::Vector3d w = x.head<3>();
    Eigen::Matrix3d dR = Eigen::Matrix3d::Identity();
    if (w.norm() > 0) dR = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    res.T = Rt(dR, x.tail<3>()) * res.T;
    const double rms = std::sqrt(sum_r2 / n);
    const bool small = w.norm() < 1e-5 && x.tail<3>().norm() < 1e-5;
    if (small && dist <= o.icp_min_dist_m + 1e-9) break;
    dist = std::max(o.icp_min_dist_m, std::min(dist * 0.7, std::max(4 * rms, o.icp_min_dist_m)));
  }
  Measure(src, tgt, o.overlap_dist_m, &res);
  return res;
}

namespace {

// Floor-plan cells whose points span at least min_bins height bins of 0.1 m.
struct WallMap {
  double cell = 0;
  std::vector<Eigen::Vector2i> cells;  // wall cells
};

WallMap WallCells(const std::vector<Eigen::Vector3f>& pts, double cell, double min_height) {
  std::map<std::pair<int, int>, uint64_t> bins;
  float zmin = 1e30f;
  for (const auto& p : pts) zmin = std::min(zmin, p.z());
  for (const auto& p : pts) {
    const int b = std::min(63, static_cast<int>((p.z() - zmin) / 0.1f));
    bins[{static_cast<int>(std::floor(p.x() / cell)),
          static_cast<int>(std::floor(p.y() / cell))}] |= uint64_t{1} << b;
  }
  const int min_bins = std::max(1, static_cast<int>(std::lround(min_height / 0.1)));
  WallMap m;
  m.cell = cell;
  for (const auto& [key, mask] : bins)
    if (__builtin_popcountll(mask) >= min_bins) m.cells.emplace_back(key.first, key.second);
  return m;
}

struct Grid {
  Eigen::Vector2i lo, size;
  std::vector<uint8_t> on;
  bool At(int x, int y) const {
    x -= lo.x();
    y -= lo.y();
    return x >= 0 && y >= 0 && x < size.x() && y < size.y() && on[y * size.x() + x];
  }
};

// Target wall cells dilated by one cell (tolerates the discretisation).
Grid Dilated(const WallMap& m) {
  Grid g;
  Eigen::Vector2i lo(1 << 30, 1 << 30), hi = -lo;
  for (const auto& c : m.cells) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  g.lo = lo - Eigen::Vector2i(1, 1);
  g.size = hi - lo + Eigen::Vector2i(3, 3);
  g.on.assign(static_cast<size_t>(g.size.x()) * g.size.y(), 0);
  for (const auto& c : m.cells)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        g.on[(c.y() + dy - g.lo.y()) * g.size.x() + (c.x() + dx - g.lo.x())] = 1;
  return g;
}

// 1D correlation of height histograms: the vertical shift src -> tgt.
double BestDz(const std::vector<Eigen::Vector3f>& src, const std::vector<Eigen::Vector3f>& tgt) {
  const double bin = 0.02;
  std::map<int, double> hs, ht;
  for (const auto& p : src) hs[static_cast<int>(std::floor(p.z() / bin))] += 1.0 / src.size();
  for (const auto& p : tgt) ht[static_cast<int>(std::floor(p.z() / bin))] += 1.0 / tgt.size();
  double best = -1, best_dz = 0;
  for (int s = -300; s <= 300; ++s) {
    double c = 0;
    for (const auto& [k, v] : hs) {
      auto it = ht.find(k + s);
      if (it != ht.end()) c += v * it->second;
    }
    if (c > best) {
      best = c;
      best_dz = s * bin;
    }
  }
  return best_dz;
}

}  // namespace

std::vector<CoarsePose> FloorPlanSearch(const std::vector<Eigen::Vector3f>& src,
                                        const std::vector<Eigen::Vector3f>& tgt,
                                        const std::vector<double>& yaws_deg,
                                        const RegistrationOptions& o) {
  const double dz = BestDz(src, tgt);
  const WallMap tc = WallCells(tgt, o.coarse_cell_m, o.wall_min_height_m);
  const WallMap tf = WallCells(tgt, o.fine_cell_m, o.wall_min_height_m);
  if (tc.cells.empty()) return {};
  const Grid gc = Dilated(tc), gf = Dilated(tf);
  std::vector<CoarsePose> all;
  for (double yaw : yaws_deg) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(yaw * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::vector<Eigen::Vector3f> rs(src.size());
    for (size_t i = 0; i < src.size(); ++i) rs[i] = (R * src[i].cast<double>()).cast<float>();
    const WallMap sc = WallCells(rs, o.coarse_cell_m, o.wall_min_height_m);
    const WallMap sf = WallCells(rs, o.fine_cell_m, o.wall_min_height_m);
    if (sc.cells.empty()) continue;
    Eigen::Vector2i slo(1 << 30, 1 << 30), shi = -slo;
    for (const auto& c : sc.cells) {
      slo = slo.cwiseMin(c);
      shi = shi.cwiseMax(c);
    }
    // Every shift that makes the two bounding boxes overlap.
    std::vector<std::pair<double, Eigen::Vector2i>> scored;
    for (int ty = gc.lo.y() - shi.y(); ty <= gc.lo.y() + gc.size.y() - slo.y(); ++ty)
      for (int tx = gc.lo.x() - shi.x(); tx <= gc.lo.x() + gc.size.x() - slo.x(); ++tx) {
        int hits = 0;
        for (const auto& c : sc.cells) hits += gc.At(c.x() + tx, c.y() + ty);
        scored.emplace_back(static_cast<double>(hits) / sc.cells.size(), Eigen::Vector2i(tx, ty));
      }
    std::stable_sort(scored.begin(), scored.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    // A few well separated maxima per yaw, refined on the fine grid.
    std::vector<Eigen::Vector2i> kept;
    for (const auto& [score, t] : scored) {
      if (static_cast<int>(kept.size()) >= 3 || score <= 0) break;
      bool near = false;
      for (const auto& k : kept) near |= (k - t).cwiseAbs().maxCoeff() <= 2;
      if (near) continue;
      kept.push_back(t);
      const double ratio = o.coarse_cell_m / o.fine_cell_m;
      const int cx = static_cast<int>(std::lround(t.x() * ratio)),
                cy = static_cast<int>(std::lround(t.y() * ratio));
      const int win = static_cast<int>(std::ceil(ratio)) + 1;
      CoarsePose best;
      best.score = -1;
      for (int ty = cy - win; ty <= cy + win; ++ty)
        for (int tx = cx - win; tx <= cx + win; ++tx) {
          int hits = 0;
          for (const auto& c : sf.cells) hits += gf.At(c.x() + tx, c.y() + ty);
          const double s = sf.cells.empty() ? 0.0 : static_cast<double>(hits) / sf.cells.size();
          if (s > best.score) {
            best.score = s;
            best.T = Rt(R, Eigen::Vector3d(tx * o.fine_cell_m, ty * o.fine_cell_m, dz));
          }
        }
      all.push_back(best);
    }
  }
  std::stable_sort(all.begin(), all.end(),
                   [](const CoarsePose& a, const CoarsePose& b) { return a.score > b.score; });
  return all;
}

}  // namespace scan2bim::registration::internal
