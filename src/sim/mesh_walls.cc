// Truth walls of mesh scenes: planar faces of wall products, split by room.
#include "internal/mesh_walls.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

#include "scan2bim/core/math.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim::sim::internal {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kVerticalMaxNz = 0.1;     // |n.z| of wall-face triangles
constexpr double kSameNormalCos = 0.9998;  // ~1.1 deg: one planar face
constexpr double kSamePlaneM = 0.01;
constexpr double kMinFaceAreaM2 = 0.5;  // smaller faces (and runs) are reveals, ends, trims
constexpr double kMinRunM = 0.2;        // shorter runs are corners of a room
constexpr double kSampleM = 0.1;        // room sampling step along a face
constexpr double kFrontM = 0.1;         // rooms are looked up this far in front of a face
constexpr double kMinRunHeightM = 0.3;
constexpr double kMaxThicknessM = 1.5;

struct Tri {
  int index;
  Vector3d a, b, c, n;
  double area;
};

std::vector<std::pair<double, double>> Merge(std::vector<std::pair<double, double>> v) {
  std::sort(v.begin(), v.end());
  std::vector<std::pair<double, double>> out;
  for (const auto& iv : v) {
    if (!out.empty() && iv.first <= out.back().second + 1e-3)
      out.back().second = std::max(out.back().second, iv.second);
    else
      out.push_back(iv);
  }
  return out;
}

// Groups one product's vertical triangles into planar faces.
void ClusterProduct(int product, std::vector<Tri> tris, WallFaces* f,
                    std::vector<int>* tri_cluster) {
  std::sort(tris.begin(), tris.end(), [](const Tri& x, const Tri& y) {
    return x.area > y.area || (x.area == y.area && x.index < y.index);
  });
  const size_t first = f->clusters.size();
  std::vector<std::vector<std::pair<double, double>>> spans;
  for (const Tri& t : tris) {
    const Vector2d n = t.n.head<2>().normalized();
    const Vector2d centre = ((t.a + t.b + t.c) / 3).head<2>();
    size_t k = first;
    for (; k < f->clusters.size(); ++k) {
      const WallCluster& c = f->clusters[k];
      if (c.n.dot(n) > kSameNormalCos && std::abs(c.n.dot(centre) - c.d) < kSamePlaneM) break;
    }
    if (k == f->clusters.size()) {
      WallCluster c;
      c.product = product;
      c.n = n;
      c.u = Vector2d(n.y(), -n.x());
      c.d = n.dot(centre);
      c.z0 = kInf;
      c.z1 = -kInf;
      f->clusters.push_back(c);
      spans.emplace_back();
    }
    WallCluster& c = f->clusters[k];
    double s0 = kInf, s1 = -kInf;
    for (const Vector3d* v : {&t.a, &t.b, &t.c}) {
      s0 = std::min(s0, c.u.dot(v->head<2>()));
      s1 = std::max(s1, c.u.dot(v->head<2>()));
      c.z0 = std::min(c.z0, v->z());
      c.z1 = std::max(c.z1, v->z());
    }
    spans[k - first].emplace_back(s0, s1);
    c.spans.push_back({s0, s1, t.area});
    c.area += t.area;
    (*tri_cluster)[t.index] = static_cast<int>(k);
  }
  for (size_t k = first; k < f->clusters.size(); ++k)
    f->clusters[k].cover = Merge(spans[k - first]);
}

// Opposite faces of the same solid and the wall thickness between them.
void PairClusters(WallFaces* f) {
  for (WallCluster& a : f->clusters) {
    for (size_t j = 0; j < f->clusters.size(); ++j) {
      const WallCluster& b = f->clusters[j];
      if (b.product != a.product || a.n.dot(b.n) > -kSameNormalCos) continue;
      const double t = a.d + b.d;  // b: n_b . p = d_b, n_b = -n_a
      if (!(t > 0.01 && t < kMaxThicknessM)) continue;
      bool overlap = false;
      for (const auto& x : a.cover)
        for (const auto& y : b.cover)
          overlap |= std::min(x.second, -y.first) - std::max(x.first, -y.second) > 0.05;
      if (overlap && (a.opposite < 0 || t < a.thickness)) {
        a.opposite = static_cast<int>(j);
        a.thickness = t;
      }
    }
  }
}

class RunFinder {
 public:
  RunFinder(const MeshScene& m, const RoomLocator& rooms, WallFaces* f)
      : m_(m), rooms_(rooms), f_(f) {}

  void Cluster(int k) {
    const WallCluster& c = f_->clusters[k];
    if (c.area < kMinFaceAreaM2) return;
    std::vector<double> heights;
    for (double z = c.z0 + 0.3; z <= c.z1 - 0.3 + 1e-9; z += 1.0) heights.push_back(z);
    if (heights.empty()) heights.push_back(0.5 * (c.z0 + c.z1));
    for (const auto& [a, b] : c.cover) {
      const int n = std::max(1, static_cast<int>(std::round((b - a) / kSampleM)));
      // Rooms seen at each sample (any height), then runs per room.
      std::map<int, std::vector<std::pair<int, double>>> seen;  // room -> (sample, height)
      for (int i = 0; i < n; ++i) {
        const double s = a + (i + 0.5) * (b - a) / n;
        for (double z : heights) {
          const int r = RoomAt(c, s, z);
          if (r >= 0 && (seen[r].empty() || seen[r].back().first != i)) seen[r].push_back({i, z});
        }
      }
      for (const auto& [room, samples] : seen) Runs(k, room, a, b, n, samples);
    }
  }

 private:
  int RoomAt(const WallCluster& c, double s, double z) const {
    const Vector2d p = c.d * c.n + s * c.u + kFrontM * c.n;
    return rooms_.Find(Vector3d(p.x(), p.y(), z));
  }

  // Boundary between s_in (room seen) and s_out (not), by bisection.
  double Edge(const WallCluster& c, int room, double z, double s_in, double s_out) const {
    for (int it = 0; it < 7; ++it) {
      const double mid = 0.5 * (s_in + s_out);
      (RoomAt(c, mid, z) == room ? s_in : s_out) = mid;
    }
    return 0.5 * (s_in + s_out);
  }

  void Runs(int k, int room, double a, double b, int n,
            const std::vector<std::pair<int, double>>& samples) {
    const WallCluster& c = f_->clusters[k];
    const double step = (b - a) / n;
    auto at = [&](int i) { return a + (i + 0.5) * step; };
    for (size_t i = 0; i < samples.size();) {
      size_t j = i;
      while (j + 1 < samples.size() && samples[j + 1].first == samples[j].first + 1) ++j;
      const int first = samples[i].first, last = samples[j].first;
      WallRun r;
      r.cluster = k;
      r.room = room;
      r.s0 = first == 0 ? a : Edge(c, room, samples[i].second, at(first), at(first - 1));
      r.s1 = last == n - 1 ? b : Edge(c, room, samples[j].second, at(last), at(last + 1));
      const MeshRoom& mr = m_.rooms[rooms_.rooms()[room]];
      r.z0 = std::max(c.z0, mr.floor_z);
      r.z1 = std::min(c.z1, mr.ceiling_z);
      if (r.s1 - r.s0 >= kMinRunM && r.z1 - r.z0 >= kMinRunHeightM &&
          c.AreaWithin(r.s0, r.s1) >= kMinFaceAreaM2)
        f_->runs.push_back(r);
      i = j + 1;
    }
  }

  const MeshScene& m_;
  const RoomLocator& rooms_;
  WallFaces* f_;
};

void PairRuns(WallFaces* f) {
  for (WallRun& r : f->runs) {
    const WallCluster& c = f->clusters[r.cluster];
    if (c.opposite < 0) continue;
    double best = 0.1;  // least overlap (m) to pair
    for (int j : f->cluster_runs[c.opposite]) {
      const WallRun& o = f->runs[j];
      const double ov = std::min(r.s1, -o.s0) - std::max(r.s0, -o.s1);
      if (ov > best) {
        best = ov;
        r.paired = j;
      }
    }
  }
}

}  // namespace

double WallCluster::AreaWithin(double s0, double s1) const {
  double a = 0;
  for (const Span& sp : spans) {
    const double ov = std::min(s1, sp.s1) - std::max(s0, sp.s0);
    if (ov > 0) a += sp.area * (sp.s1 > sp.s0 ? ov / (sp.s1 - sp.s0) : 1.0);
  }
  return a;
}

int WallFaces::RunAt(int cluster, const Vector3d& p, int room) const {
  if (cluster < 0) return -1;
  const WallCluster& c = clusters[cluster];
  const double s = c.u.dot(p.head<2>());
  int any = -1;
  for (int r : cluster_runs[cluster]) {
    const WallRun& w = runs[r];
    if (s < w.s0 - 0.02 || s > w.s1 + 0.02 || p.z() < w.z0 - 0.05 || p.z() > w.z1 + 0.05) continue;
    if (w.room == room) return r;
    if (any < 0) any = r;
  }
  return any;
}

WallFaces ExtractWallFaces(const MeshScene& m, const RoomLocator& rooms) {
  WallFaces f;
  f.tri_cluster.assign(m.triangles.size(), -1);
  std::map<int, std::vector<Tri>> per_product;
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    const MeshProduct& p = m.products[m.tri_product[i]];
    if (p.role != "wall" || m.tri_class[i] != static_cast<int>(PointClass::kWall)) continue;
    Tri t{static_cast<int>(i),
          m.vertices[m.triangles[i][0]],
          m.vertices[m.triangles[i][1]],
          m.vertices[m.triangles[i][2]],
          Vector3d::Zero(),
          0};
    const Vector3d cr = (t.b - t.a).cross(t.c - t.a);
    t.area = 0.5 * cr.norm();
    if (t.area < 1e-8) continue;
    t.n = cr.normalized();
    if (std::abs(t.n.z()) > kVerticalMaxNz) continue;
    per_product[m.tri_product[i]].push_back(t);
  }
  for (auto& [product, tris] : per_product)
    ClusterProduct(product, std::move(tris), &f, &f.tri_cluster);
  PairClusters(&f);
  RunFinder finder(m, rooms, &f);
  for (size_t k = 0; k < f.clusters.size(); ++k) finder.Cluster(static_cast<int>(k));
  f.cluster_runs.assign(f.clusters.size(), {});
  for (size_t r = 0; r < f.runs.size(); ++r)
    f.cluster_runs[f.runs[r].cluster].push_back(static_cast<int>(r));
  PairRuns(&f);
  return f;
}

}  // namespace scan2bim::sim::internal
