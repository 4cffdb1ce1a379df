// Mesh scene -> labelled triangles and truth elements in the simulator's truth
// format: rooms, floors, ceilings, walls (face runs), doors, windows, others.
#include "internal/mesh_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "internal/mesh_prepare.h"
#include "internal/scene_mesh.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim::sim::internal {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using nlohmann::json;

constexpr double kBackOffM = 0.05;    // room of a hit: looked up this far back along the ray
constexpr double kNormalOffM = 0.1;   // else this far off the surface, on the sensor's side
constexpr double kWorldMarginM = 12;  // outside world: far walls around the building
constexpr double kWorldEdgeM = 5;     // its quads split to this (huge boxes slow the ray caster)

std::string Id(const char* prefix, int i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s_%03d", prefix, i);
  return buf;
}

json Xy(const Vector2d& v) { return json::array({v.x() + 0.0, v.y() + 0.0}); }

void AddRooms(const MeshModelContext& c, json* el) {
  const int R = static_cast<int>(c.rooms.size());
  for (int k = 0; k < R; ++k) {
    const MeshRoom& r = c.Room(k);
    json poly = json::array(), walls = json::array();
    for (const auto& v : r.polygon) poly.push_back(Xy(v));
    for (size_t w = 0; w < c.faces->runs.size(); ++w)
      if (c.faces->runs[w].room == k) walls.push_back(c.RunElement(static_cast<int>(w)));
    const double h = r.ceiling_z - r.floor_z;
    el->push_back({{"id", Id("room", k)},
                   {"index", k},
                   {"class", "room"},
                   {"name", r.name},
                   {"long_name", r.long_name},
                   {"ifc_global_id", r.global_id},
                   {"source", r.source},
                   {"storey", r.storey >= 0 ? json(c.m.storeys[r.storey].name) : json(nullptr)},
                   {"polygon", poly},
                   {"floor_z", r.floor_z},
                   {"ceiling_z", r.ceiling_z},
                   {"top_z", r.top_z},
                   {"height", h},
                   {"area", r.area},
                   {"volume", r.volume},
                   {"floor", R + k},
                   {"ceiling", 2 * R + k},
                   {"walls", walls}});
  }
  for (int kind = 0; kind < 2; ++kind)
    for (int k = 0; k < R; ++k) {
      const MeshRoom& r = c.Room(k);
      el->push_back({{"id", Id(kind ? "ceiling" : "floor", k)},
                     {"index", (kind + 1) * R + k},
                     {"class", kind ? "ceiling" : "floor"},
                     {"room", k},
                     {"z", kind ? r.ceiling_z : r.floor_z},
                     {"area", r.area}});
    }
}

void AddWalls(const MeshModelContext& c, json* el) {
  const WallFaces& f = *c.faces;
  for (size_t i = 0; i < f.runs.size(); ++i) {
    const WallRun& r = f.runs[i];
    const WallCluster& w = f.clusters[r.cluster];
    const MeshProduct& p = c.m.products[w.product];
    json e = {{"id", Id("wall", static_cast<int>(i))},
              {"index", c.RunElement(static_cast<int>(i))},
              {"class", "wall"},
              {"room", r.room},
              {"start", Xy(r.Start(w))},
              {"end", Xy(r.End(w))},
              {"bottom_z", r.z0},
              {"top_z", r.z1},
              {"height", r.z1 - r.z0},
              {"length", r.s1 - r.s0},
              {"normal", {w.n.x() + 0.0, w.n.y() + 0.0, 0.0}},
              {"offset", w.d + 0.0},
              {"paired_with", c.RunElement(r.paired)},
              {"exterior", r.paired < 0},
              {"ifc_global_id", p.global_id},
              {"name", p.name}};
    if (w.thickness > 0) e["thickness"] = w.thickness;
    el->push_back(e);
  }
}

// Products of class other on the selected storey: one truth element each.
void AddOthers(MeshModelContext* c, json* el) {
  std::vector<Vector3d> lo(c->m.products.size(), Vector3d::Constant(kInf)),
      hi(c->m.products.size(), Vector3d::Constant(-kInf));
  for (size_t i = 0; i < c->m.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      lo[c->m.tri_product[i]] =
          lo[c->m.tri_product[i]].cwiseMin(c->m.vertices[c->m.triangles[i][k]]);
      hi[c->m.tri_product[i]] =
          hi[c->m.tri_product[i]].cwiseMax(c->m.vertices[c->m.triangles[i][k]]);
    }
  std::vector<int> element(c->m.products.size(), -1);
  int n = 0;
  for (size_t i = 0; i < c->m.products.size(); ++i) {
    const MeshProduct& p = c->m.products[i];
    if (p.cls != static_cast<int>(PointClass::kOther) || lo[i].x() > hi[i].x()) continue;
    if (c->m.storey >= 0 && p.storey != c->m.storey) continue;
    const Vector3d base(0.5 * (lo[i].x() + hi[i].x()), 0.5 * (lo[i].y() + hi[i].y()),
                        lo[i].z() + 0.1);
    element[i] = static_cast<int>(el->size());
    el->push_back({{"id", Id("other", n++)},
                   {"index", element[i]},
                   {"class", "other"},
                   {"name", p.name},
                   {"ifc_class", p.ifc_class},
                   {"ifc_global_id", p.global_id},
                   {"min", {lo[i].x(), lo[i].y(), lo[i].z()}},
                   {"max", {hi[i].x(), hi[i].y(), hi[i].z()}},
                   {"room", c->locator->Find(base)}});
  }
  for (size_t t = 0; t < c->m.triangles.size(); ++t)
    if (c->tri_cls[t] == static_cast<int>(PointClass::kOther) && element[c->m.tri_product[t]] >= 0)
      c->tri_element[t] = element[c->m.tri_product[t]];
}

void Quad(std::vector<LabelledTriangle>* out, const Vector3d& a, const Vector3d& b,
          const Vector3d& c, const Vector3d& d) {
  LabelledTriangle t;
  t.cls = static_cast<int>(PointClass::kOther);
  t.a = a, t.b = b, t.c = c;
  SplitLong(t, -1, out, nullptr, kWorldEdgeM);
  t.b = c, t.c = d;
  SplitLong(t, -1, out, nullptr, kWorldEdgeM);
}

// Ground 0.2 m below everything and far walls around, as the polygon scenes.
void AddOutsideWorld(const MeshScene& m, std::vector<LabelledTriangle>* out) {
  Vector3d lo = Vector3d::Constant(kInf), hi = Vector3d::Constant(-kInf);
  for (const Vector3d& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  if (lo.x() > hi.x()) return;
  const double gz = lo.z() - 0.2, tz = hi.z() + 10, x0 = lo.x() - kWorldMarginM,
               x1 = hi.x() + kWorldMarginM, y0 = lo.y() - kWorldMarginM,
               y1 = hi.y() + kWorldMarginM;
  Quad(out, {x0, y0, gz}, {x1, y0, gz}, {x1, y1, gz}, {x0, y1, gz});
  const Vector2d c[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  for (int k = 0; k < 4; ++k) {
    const Vector2d a = c[k], b = c[(k + 1) % 4];
    Quad(out, {a.x(), a.y(), gz}, {b.x(), b.y(), gz}, {b.x(), b.y(), tz}, {a.x(), a.y(), tz});
  }
}

json Info(const MeshModelContext& c) {
  const MeshScene& m = c.m;
  std::vector<double> t;
  for (const WallRun& r : c.faces->runs)
    if (c.faces->clusters[r.cluster].thickness > 0)
      t.push_back(c.faces->clusters[r.cluster].thickness);
  std::sort(t.begin(), t.end());
  json info = {{"source", m.source_file},
               {"schema", m.schema},
               {"storey", m.storey >= 0 ? json(m.storeys[m.storey].name) : json(nullptr)},
               {"door_state", m.door_state},
               {"synthetic_floor_triangles", m.synthetic_floor_triangles},
               {"synthetic_ceiling_triangles", m.synthetic_ceiling_triangles},
               {"floor_from_other_triangles", m.floor_from_other_triangles},
               {"rooms_in_truth", c.rooms.size()},
               {"openings_not_in_truth", c.skipped},
               {"warnings", m.warnings}};
  json out = {{"mesh_scene", info}};
  if (!t.empty()) out["wall_thickness"] = t[t.size() / 2];  // median of the truth walls
  return out;
}

std::shared_ptr<MeshModelContext> MakeContext(const MeshScene& m) {
  auto ctx = std::make_shared<MeshModelContext>(m);
  ctx->rooms = m.SelectedRooms();
  ctx->locator = std::make_shared<RoomLocator>(m, ctx->rooms);
  ctx->faces = std::make_shared<WallFaces>(ExtractWallFaces(m, *ctx->locator));
  ctx->wall0 = 3 * static_cast<int>(ctx->rooms.size());
  ctx->tri_cls = m.tri_class;
  ctx->tri_element.assign(m.triangles.size(), -1);
  ctx->tri_hidden.assign(m.triangles.size(), false);
  ctx->children.assign(m.products.size(), {});
  for (size_t i = 0; i < m.products.size(); ++i)
    if (m.products[i].parent >= 0)
      ctx->children[m.products[i].parent].push_back(static_cast<int>(i));
  return ctx;
}

// The visible triangles with their resolved class and element, split for the ray caster.
void EmitTriangles(const MeshModelContext& c, std::vector<LabelledTriangle>* out,
                   std::vector<int>* cluster) {
  const MeshScene& m = c.m;
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    if (c.tri_hidden[i]) continue;
    LabelledTriangle t;
    t.a = m.vertices[m.triangles[i][0]];
    t.b = m.vertices[m.triangles[i][1]];
    t.c = m.vertices[m.triangles[i][2]];
    t.cls = c.tri_cls[i];
    t.element = c.tri_element[i];
    SplitLong(t, t.cls == static_cast<int>(PointClass::kWall) ? c.faces->tri_cluster[i] : -1, out,
              cluster);
  }
}

// Per-point labels: the room the hit surface faces (behind the hit towards
// the sensor, else off the surface on the sensor's side, for grazing rays),
// and for floors / ceilings / walls the element of that room or wall run.
decltype(SceneModel::relabel) Relabeller(std::shared_ptr<MeshModelContext> ctx,
                                         std::shared_ptr<std::vector<int>> cluster) {
  const int R = static_cast<int>(ctx->rooms.size());
  return [ctx, cluster, R](const Vector3d& p, const Vector3d& dir, const LabelledTriangle& tri,
                           int32_t triangle, int32_t* element, int32_t* room) {
    int r = ctx->locator->Find(p - kBackOffM * dir);
    if (r < 0) {
      Vector3d n = (tri.b - tri.a).cross(tri.c - tri.a).normalized();
      if (n.dot(dir) > 0) n = -n;
      r = ctx->locator->Find(p + kNormalOffM * n);
    }
    *room = r;
    switch (static_cast<PointClass>(tri.cls)) {
      case PointClass::kFloor:
        *element = r >= 0 ? R + r : -1;
        break;
      case PointClass::kCeiling:
        *element = r >= 0 ? 2 * R + r : -1;
        break;
      case PointClass::kWall:
        *element = ctx->RunElement(ctx->faces->RunAt((*cluster)[triangle], p, r));
        break;
      default:
        break;
    }
  };
}

}  // namespace

SceneModel BuildMeshSceneModel(const Scene& scene) {
  auto ctx = MakeContext(*scene.mesh);
  SceneModel model;
  AddRooms(*ctx, &model.elements);
  AddWalls(*ctx, &model.elements);
  AddOpenings(ctx.get(), &model.elements);
  AddOthers(ctx.get(), &model.elements);
  auto cluster = std::make_shared<std::vector<int>>();  // wall face cluster per output triangle
  EmitTriangles(*ctx, &model.triangles, cluster.get());
  AddOutsideWorld(ctx->m, &model.triangles);
  cluster->resize(model.triangles.size(), -1);
  model.relabel = Relabeller(ctx, cluster);
  model.room_at = [ctx](const Vector3d& p) { return ctx->locator->Find(p); };
  model.info = Info(*ctx);
  return model;
}

}  // namespace scan2bim::sim::internal
