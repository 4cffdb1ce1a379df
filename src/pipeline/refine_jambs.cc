// Door jambs (paper 001 section 5, the door case): the jamb faces (lining or
// bare reveal) and the head found among the snapped planes, their depth
// through the wall from the back edge of the jamb faces, and a closed U of
// lining boards as the door's mesh.
#include <cmath>
#include <string>

#include "internal/refine.h"

namespace scan2bim::pipeline::internal {
namespace {

// Thickness of the rebuilt lining boards behind the jamb faces: not observed
// (a lining is flush with the reveal), a common 2 cm board.
constexpr double kLiningM = 0.02;

}  // namespace

bool MeasureJamb(std::vector<FramePlane>* planes, const std::vector<Eigen::Vector3d>& local,
                 const Rect& r, const RefineOptions& o, OpeningRefinement* out) {
  const double tol = o.face_tol_m;
  const double mid_s = 0.5 * (r.s0 + r.s1), mid_z = 0.5 * (r.z0 + r.z1);
  // A jamb face runs behind the wall face; an open leaf hides its room-side
  // part (so it need not reach q = 0) and stands in front (lo above -tol).
  auto jamb = [&](const FramePlane& p) { return p.lo[2] < -tol; };
  Take(planes, 2, 1, "wall_face", [&](const FramePlane& p) { return std::abs(p.offset_m) < tol; });
  FramePlane* jl = Take(planes, 0, 1, "jamb_left",
                        [&](const FramePlane& p) { return p.offset_m < mid_s && jamb(p); });
  FramePlane* jr = Take(planes, 0, -1, "jamb_right",
                        [&](const FramePlane& p) { return p.offset_m > mid_s && jamb(p); });
  FramePlane* hd = Take(planes, 1, -1, "head",
                        [&](const FramePlane& p) { return p.offset_m > mid_z && jamb(p); });
  FramePlane* fl = Take(planes, 1, 1, "floor",
                        [&](const FramePlane& p) { return std::abs(p.offset_m - r.z0) < 0.05; });
  for (FramePlane& p : *planes)
    if (p.role.empty()) p.role = "other";
  std::string missing;
  if (!jl) missing += " jamb_left";
  if (!jr) missing += " jamb_right";
  if (!hd) missing += " head";
  if (!missing.empty()) {
    out->reason = "planes not found:" + missing;
    return false;
  }
  const double floor = fl ? fl->offset_m : r.z0;
  out->width_m = jr->offset_m - jl->offset_m;
  out->height_m = hd->offset_m - floor;
  out->reveal_depth_m = -DeepestBack(local, {jl, jr, hd}, 0.0, o);
  out->ok = out->reveal_depth_m > 0;
  if (!out->ok) out->reason = "jamb depth not positive";
  return out->ok;
}

void BuildJambMesh(const LocalFrame& f, const std::vector<Eigen::Vector3d>& local,
                   const RefineOptions& o, OpeningRefinement* out) {
  double jl = 0, jr = 0, hd = 0, floor = 0;
  bool has_floor = false;
  for (const FramePlane& p : out->planes) {
    if (p.role == "jamb_left") jl = p.offset_m;
    if (p.role == "jamb_right") jr = p.offset_m;
    if (p.role == "head") hd = p.offset_m;
    if (p.role == "floor") {
      floor = p.offset_m;
      has_floor = true;
    }
  }
  if (!has_floor) floor = hd - out->height_m;
  const double q0 = -out->reveal_depth_m, L = kLiningM;
  TriMesh m = LocalBoxMesh(f, Rect{jl - L, jl, floor, hd + L}, q0, 0);
  m.Append(LocalBoxMesh(f, Rect{jr, jr + L, floor, hd + L}, q0, 0));
  m.Append(LocalBoxMesh(f, Rect{jl, jr, hd, hd + L}, q0, 0));
  out->mesh = m;
  // Accuracy on the jamb and head faces and the wall face around the doorway.
  TriMesh s = m;
  const double M = o.margin_m;
  s.Append(LocalQuad(f, 2, 1, 0, jl - L - M, jl - L, floor, hd + L + M));
  s.Append(LocalQuad(f, 2, 1, 0, jr + L, jr + L + M, floor, hd + L + M));
  s.Append(LocalQuad(f, 2, 1, 0, jl - L, jr + L, hd + L, hd + L + M));
  if (has_floor) s.Append(LocalQuad(f, 1, 1, floor, q0, o.front_m, jl - L - M, jr + L + M));
  out->surfaces = s;
  MeasureFit(f, local, s, o.fit_max_m, out);
}

}  // namespace scan2bim::pipeline::internal
