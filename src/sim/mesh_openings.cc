// Doors and windows of mesh scenes: host wall run, size and centre on the host
// face, reveals relabelled, open door leaves hidden.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "internal/mesh_model.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim::sim::internal {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using nlohmann::json;

constexpr double kHostSlackM = 0.3;  // opening centre at most thickness + this from its host face
constexpr double kUnknownThicknessM = 0.3;
constexpr double kRevealMaxCos = 0.3;  // reveal faces are (near) perpendicular to the host face
constexpr double kRevealSlackM = 0.02;

struct Extent {  // points in a run's face frame
  double s0 = kInf, s1 = -kInf, z0 = kInf, z1 = -kInf;
};

Extent ExtentIn(const WallCluster& c, const std::vector<Vector3d>& pts) {
  Extent e;
  for (const Vector3d& p : pts) {
    const double s = c.u.dot(p.head<2>());
    e.s0 = std::min(e.s0, s);
    e.s1 = std::max(e.s1, s);
    e.z0 = std::min(e.z0, p.z());
    e.z1 = std::max(e.z1, p.z());
  }
  return e;
}

class OpeningResolver {
 public:
  explicit OpeningResolver(MeshModelContext* ctx) : ctx_(*ctx), f_(*ctx->faces) {
    product_tris_.resize(ctx_.m.products.size());
    for (size_t i = 0; i < ctx_.m.triangles.size(); ++i)
      product_tris_[ctx_.m.tri_product[i]].push_back(static_cast<int>(i));
  }

  void Add(const MeshOpening& o, bool door, int index, json* elements) {
    const MeshProduct& p = ctx_.m.products[o.product];
    const std::vector<int> parts = ctx_.Descendants(o.product);
    const std::vector<Vector3d> own = Points(parts);
    const std::vector<Vector3d> ref = o.opening.empty() ? own : o.opening;
    int run = -1;
    if (!ref.empty()) {
      const Vector3d centre = Centre(own.empty() ? ref : own);
      run = HostRun(ref, centre, o.host, true);
      if (run < 0) run = HostRun(ref, centre, o.host, false);
    }
    if (run < 0) {
      if (ctx_.m.storey < 0 || o.storey == ctx_.m.storey)
        ctx_.skipped.push_back(
            {{"class", door ? "door" : "window"},
             {"ifc_global_id", p.global_id},
             {"name", p.name},
             {"reason", ref.empty() ? "no geometry" : "no wall face of a room hosts it"}});
      return;
    }
    const WallRun& r = f_.runs[run];
    const WallCluster& c = f_.clusters[r.cluster];
    const Extent e = ExtentIn(c, ref);
    const int element = static_cast<int>(elements->size());
    const DoorState state = door ? ctx_.m.DoorStateOf(index) : DoorState::kOpen;
    elements->push_back(Element(o, door, element, run, e, state));
    Reveals(c, e, door, element);
    for (int part : parts)
      for (int t : product_tris_[part]) {
        ctx_.tri_element[t] = element;
        if (door && state == DoorState::kOpen) ctx_.tri_hidden[t] = true;
      }
  }

 private:
  std::vector<Vector3d> Points(const std::vector<int>& parts) const {
    std::vector<Vector3d> out;
    for (int part : parts)
      for (int t : product_tris_[part])
        for (int k = 0; k < 3; ++k) out.push_back(ctx_.m.vertices[ctx_.m.triangles[t][k]]);
    return out;
  }
  static Vector3d Centre(const std::vector<Vector3d>& pts) {
    Vector3d lo = pts[0], hi = pts[0];
    for (const Vector3d& p : pts) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    return 0.5 * (lo + hi);
  }

  // The run hosting the opening: overlapping at least half its width and
  // height, nearest to the element's centre; host_only: runs of `host`.
  int HostRun(const std::vector<Vector3d>& ref, const Vector3d& centre, int host,
              bool host_only) const {
    if (host_only && host < 0) return -1;
    int best = -1;
    double best_dist = kInf;
    for (size_t i = 0; i < f_.runs.size(); ++i) {
      const WallRun& r = f_.runs[i];
      const WallCluster& c = f_.clusters[r.cluster];
      if (host_only && c.product != host) continue;
      const Extent e = ExtentIn(c, ref);
      const double dist = std::abs(c.n.dot(centre.head<2>()) - c.d);
      const double t = c.thickness > 0 ? c.thickness : kUnknownThicknessM;
      if (dist > t + kHostSlackM) continue;
      if (std::min(e.s1, r.s1) - std::max(e.s0, r.s0) < 0.5 * (e.s1 - e.s0)) continue;
      if (std::min(e.z1, r.z1) - std::max(e.z0, r.z0) < 0.5 * (e.z1 - e.z0)) continue;
      if (dist < best_dist - 1e-6) {
        best_dist = dist;
        best = static_cast<int>(i);
      }
    }
    return best;
  }

  // Every run of the host's wall the opening passes through, host first.
  json Cuts(int host_run, const Extent& e) const {
    const WallCluster& hc = f_.clusters[f_.runs[host_run].cluster];
    json cuts = json::array({ctx_.RunElement(host_run)});
    for (size_t i = 0; i < f_.runs.size(); ++i) {
      const WallRun& r = f_.runs[i];
      if (static_cast<int>(i) == host_run || f_.clusters[r.cluster].product != hc.product) continue;
      const WallCluster& c = f_.clusters[r.cluster];
      const double s_mid = 0.5 * (e.s0 + e.s1);
      const Vector2d mid = hc.d * hc.n + s_mid * hc.u;
      const double s = c.u.dot(mid);
      const double half = 0.5 * (e.s1 - e.s0);
      if (c.n.dot(hc.n) > -0.99 || s + half < r.s0 || s - half > r.s1) continue;
      if (e.z1 < r.z0 || e.z0 > r.z1 || std::abs(c.n.dot(mid) - c.d) > hc.thickness + 0.05)
        continue;
      cuts.push_back(ctx_.RunElement(static_cast<int>(i)));
    }
    return cuts;
  }

  json Element(const MeshOpening& o, bool door, int element, int run, const Extent& e,
               DoorState state) const {
    const WallRun& r = f_.runs[run];
    const WallCluster& c = f_.clusters[r.cluster];
    const MeshProduct& p = ctx_.m.products[o.product];
    const Vector2d mid = c.d * c.n + 0.5 * (e.s0 + e.s1) * c.u;
    char id[32];
    std::snprintf(id, sizeof id, "%s_%03d", door ? "door" : "window", door ? doors_++ : windows_++);
    json j = {{"id", id},
              {"index", element},
              {"class", door ? "door" : "window"},
              {"host", ctx_.RunElement(run)},
              {"room", r.room},
              {"center", {mid.x(), mid.y(), 0.5 * (e.z0 + e.z1)}},
              {"width", e.s1 - e.s0},
              {"height", e.z1 - e.z0},
              {"bottom", e.z0 - ctx_.Room(r.room).floor_z},
              {"normal", {c.n.x(), c.n.y(), 0.0}},
              {"cuts", Cuts(run, e)},
              {"ifc_global_id", p.global_id},
              {"name", p.name},
              {"overall_width", o.overall_width ? json(*o.overall_width) : json(nullptr)},
              {"overall_height", o.overall_height ? json(*o.overall_height) : json(nullptr)},
              {"size_from", o.opening.empty() ? "element geometry" : "IfcOpeningElement"}};
    if (door) j["state"] = state == DoorState::kClosed ? "closed" : "open";
    if (!door && o.glass_parts > 0) j["parts"] = o.glass_parts;
    return j;
  }

  // Wall triangles of the host solid lining the opening become door / window.
  void Reveals(const WallCluster& c, const Extent& e, bool door, int element) {
    const double t = c.thickness > 0 ? c.thickness : kUnknownThicknessM;
    const double k = kRevealSlackM;
    for (int i : product_tris_[c.product]) {
      if (ctx_.tri_cls[i] != static_cast<int>(PointClass::kWall)) continue;
      const auto& tri = ctx_.m.triangles[i];
      const Vector3d &a = ctx_.m.vertices[tri[0]], &b = ctx_.m.vertices[tri[1]],
                     &d = ctx_.m.vertices[tri[2]];
      const Vector3d g = (a + b + d) / 3, n = (b - a).cross(d - a).normalized();
      const double s = c.u.dot(g.head<2>()), q = c.n.dot(g.head<2>()) - c.d;
      if (s < e.s0 - k || s > e.s1 + k || g.z() < e.z0 - k || g.z() > e.z1 + k || q > k ||
          q < -t - k)
        continue;
      if (std::abs(n.head<2>().dot(c.n)) > kRevealMaxCos) continue;
      ctx_.tri_cls[i] = static_cast<int>(door ? PointClass::kDoor : PointClass::kWindow);
      ctx_.tri_element[i] = element;
    }
  }

  MeshModelContext& ctx_;
  const WallFaces& f_;
  std::vector<std::vector<int>> product_tris_;
  mutable int doors_ = 0, windows_ = 0;
};

}  // namespace

std::vector<int> MeshModelContext::Descendants(int product) const {
  std::vector<int> out = {product};
  for (size_t k = 0; k < out.size(); ++k)
    for (int c : children[out[k]]) out.push_back(c);
  return out;
}

void AddOpenings(MeshModelContext* ctx, json* elements) {
  OpeningResolver resolver(ctx);
  for (size_t i = 0; i < ctx->m.doors.size(); ++i)
    resolver.Add(ctx->m.doors[i], true, static_cast<int>(i), elements);
  for (size_t i = 0; i < ctx->m.windows.size(); ++i)
    resolver.Add(ctx->m.windows[i], false, static_cast<int>(i), elements);
}

}  // namespace scan2bim::sim::internal
