// Shared by the scene -> triangles builders (scene_mesh.cc,
// scene_mesh_openings.cc): labelled triangles, quads and boxes, a face
// rectangle minus its holes, element ids.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "scan2bim/core/point_cloud.h"
#include "scene_mesh.h"

namespace scan2bim::sim::internal {

// "door_007" style ids, as the report's.
inline std::string Id(const char* prefix, int i) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%s_%03d", prefix, i);
  return buf;
}

class MeshBuilder {
 public:
  std::vector<LabelledTriangle>* out;
  int cls = 0, element = -1, room = -1;

  void Label(PointClass c, int e, int r) {
    cls = static_cast<int>(c);
    element = e;
    room = r;
  }
  void Tri(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    if ((b - a).cross(c - a).norm() < 1e-12) return;
    LabelledTriangle t;
    t.a = a;
    t.b = b;
    t.c = c;
    t.cls = cls;
    t.element = element;
    t.room = room;
    out->push_back(t);
  }
  void Quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
            const Eigen::Vector3d& d) {
    Tri(a, b, c);
    Tri(a, c, d);
  }
  // Parallelepiped origin + [0,1]^3 spanned by e1, e2, e3.
  void Box(const Eigen::Vector3d& o, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
           const Eigen::Vector3d& e3) {
    Quad(o, o + e2, o + e2 + e1, o + e1);
    Quad(o + e3, o + e3 + e1, o + e3 + e1 + e2, o + e3 + e2);
    Quad(o, o + e1, o + e1 + e3, o + e3);
    Quad(o + e2, o + e2 + e3, o + e2 + e3 + e1, o + e2 + e1);
    Quad(o, o + e3, o + e3 + e2, o + e2);
    Quad(o + e1, o + e1 + e2, o + e1 + e2 + e3, o + e1 + e3);
  }
};

// A vertical rectangle [S0,S1] x [Z0,Z1] of a face frame minus holes, as
// sub-rectangles: per s slab between hole edges, the z intervals left open.
template <class Map>
void EmitFaceWithHoles(MeshBuilder* mb, double S0, double S1, double Z0, double Z1,
                       const std::vector<Hole>& holes, const Map& to3d) {
  std::vector<double> xs = {S0, S1};
  for (const Hole& h : holes) {
    if (h.s0 > S0 && h.s0 < S1) xs.push_back(h.s0);
    if (h.s1 > S0 && h.s1 < S1) xs.push_back(h.s1);
  }
  std::sort(xs.begin(), xs.end());
  for (size_t i = 0; i + 1 < xs.size(); ++i) {
    double xa = xs[i], xb = xs[i + 1];
    if (xb - xa < 1e-9) continue;
    std::vector<std::pair<double, double>> cut;
    for (const Hole& h : holes)
      if (h.s0 <= xa + 1e-9 && h.s1 >= xb - 1e-9 && h.z1 > Z0 && h.z0 < Z1)
        cut.emplace_back(std::max(h.z0, Z0), std::min(h.z1, Z1));
    std::sort(cut.begin(), cut.end());
    double z = Z0;
    auto emit = [&](double za, double zb) {
      if (zb - za < 1e-9) return;
      mb->Quad(to3d(xa, za), to3d(xb, za), to3d(xb, zb), to3d(xa, zb));
    };
    for (const auto& c : cut) {
      emit(z, c.first);
      z = std::max(z, c.second);
    }
    emit(z, Z1);
  }
}

// Doors and windows: their truth elements (with the detail truth), reveals,
// linings and leaves, frames and sill boards; door0 / window0 the first
// element index of each.
void AddDoors(const Scene& scene, const ResolvedScene& rs, int door0, nlohmann::json* el,
              MeshBuilder* mb);
void AddWindows(const Scene& scene, const ResolvedScene& rs, int window0, nlohmann::json* el,
                MeshBuilder* mb);

}  // namespace scan2bim::sim::internal
