// Window frames (paper 001 section 5.3): the snapped planes given roles
// (wall face, frame face, reveals, sill, lintel, the frame's side faces, a
// sill board's front), the frame's dimensions and its rebuilt mesh.
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "internal/frame_mesh.h"
#include "internal/refine.h"

namespace scan2bim::pipeline::internal {

using Eigen::Vector3d;

namespace {

// Glass pane thickness of the rebuilt window (not observed: glass returns no points).
constexpr double kGlassM = 0.006;

// The planes given a frame role; null where none was seen.
struct FrameRoles {
  FramePlane *face = nullptr, *reveal_left = nullptr, *reveal_right = nullptr, *sill = nullptr,
             *lintel = nullptr;
  FramePlane *frame_left = nullptr, *frame_right = nullptr, *frame_bottom = nullptr,
             *frame_top = nullptr, *sill_front = nullptr;
  bool board = false;  // the sill surface reaches into the room (a sill board)
};

// Paper 001 5.3: the wall face, the frame face and the reveal-side planes
// (reveals, sill, lintel: they reach the wall face and run behind it, unlike
// an open leaf).
FrameRoles TakeReveals(std::vector<FramePlane>* planes, const Rect& r, double tol) {
  const double mid_s = 0.5 * (r.s0 + r.s1), mid_z = 0.5 * (r.z0 + r.z1);
  auto touches_face = [&](const FramePlane& p) { return p.hi[2] > -tol && p.lo[2] < -tol; };
  FrameRoles f;
  Take(planes, 2, 1, "wall_face", [&](const FramePlane& p) { return std::abs(p.offset_m) < tol; });
  f.face = Take(planes, 2, 1, "frame_face", [&](const FramePlane& p) {
    return p.offset_m < -tol && p.lo[0] > r.s0 - tol && p.hi[0] < r.s1 + tol;
  });
  f.reveal_left = Take(planes, 0, 1, "reveal_left",
                       [&](const FramePlane& p) { return p.offset_m < mid_s && touches_face(p); });
  f.reveal_right = Take(planes, 0, -1, "reveal_right",
                        [&](const FramePlane& p) { return p.offset_m > mid_s && touches_face(p); });
  f.sill = Take(planes, 1, 1, "sill",
                [&](const FramePlane& p) { return p.offset_m < mid_z && touches_face(p); });
  f.lintel = Take(planes, 1, -1, "lintel",
                  [&](const FramePlane& p) { return p.offset_m > mid_z && touches_face(p); });
  return f;
}

// A partial view (one corner, paper 001 4.2.1): the sides not seen take the
// TLS opening's edge, the profile measured on the seen sides holds for all
// (the paper's constant-geometry assumption). Returns the roles so made.
std::string FallBackToTls(std::vector<FramePlane>* planes, const Rect& r, FrameRoles* f) {
  std::string from_tls;
  auto fallback = [&](FramePlane* p, int axis, int sign, const char* role, double offset) {
    if (p) return p;
    FramePlane q;
    q.role = role;
    q.axis = axis;
    q.sign = sign;
    q.offset_m = offset;
    q.from_tls = true;
    q.lo[0] = r.s0, q.hi[0] = r.s1, q.lo[1] = r.z0, q.hi[1] = r.z1;
    q.lo[2] = f->face->offset_m, q.hi[2] = 0;
    q.lo[axis] = q.hi[axis] = offset;
    planes->push_back(q);  // capacity reserved by the caller: earlier pointers stay valid
    from_tls += std::string(" ") + role;
    return &planes->back();
  };
  f->reveal_left = fallback(f->reveal_left, 0, 1, "reveal_left", r.s0);
  f->reveal_right = fallback(f->reveal_right, 0, -1, "reveal_right", r.s1);
  f->sill = fallback(f->sill, 1, 1, "sill", r.z0);
  f->lintel = fallback(f->lintel, 1, -1, "lintel", r.z1);
  return from_tls;
}

// The frame's side faces (inside the reveals, behind the frame face) and a
// sill board's front.
void TakeFrameSides(std::vector<FramePlane>* planes, const Rect& r, const RefineOptions& o,
                    FrameRoles* f) {
  const double tol = o.face_tol_m, step = o.min_step_m;
  const double mid_s = 0.5 * (r.s0 + r.s1), mid_z = 0.5 * (r.z0 + r.z1);
  const FramePlane &ff = *f->face, &rl = *f->reveal_left, &rr = *f->reveal_right, &sl = *f->sill,
                   &li = *f->lintel;
  auto behind = [&](const FramePlane& p) { return p.hi[2] < ff.offset_m + tol; };
  f->frame_left = Take(planes, 0, 1, "frame_left", [&](const FramePlane& p) {
    return p.offset_m > rl.offset_m + step && p.offset_m < mid_s && behind(p);
  });
  f->frame_right = Take(planes, 0, -1, "frame_right", [&](const FramePlane& p) {
    return p.offset_m < rr.offset_m - step && p.offset_m > mid_s && behind(p);
  });
  f->frame_bottom = Take(planes, 1, 1, "frame_bottom", [&](const FramePlane& p) {
    return p.offset_m > sl.offset_m + step && p.offset_m < mid_z && behind(p);
  });
  f->frame_top = Take(planes, 1, -1, "frame_top", [&](const FramePlane& p) {
    return p.offset_m < li.offset_m - step && p.offset_m > mid_z && behind(p);
  });
  f->board = sl.hi[2] > tol;
  if (f->board)
    f->sill_front = Take(planes, 2, 1, "sill_front", [&](const FramePlane& p) {
      return p.offset_m > tol && p.hi[1] < sl.offset_m + tol;
    });
}

// The frame's dimensions from its planes: width and height between the
// reveals, the bar (median over the sides seen) and the depth behind the face.
bool FrameDimensions(const FrameRoles& f, OpeningRefinement* out) {
  out->width_m = f.reveal_right->offset_m - f.reveal_left->offset_m;
  out->height_m = f.lintel->offset_m - f.sill->offset_m;
  out->frame_offset_m = -f.face->offset_m;
  out->sill_depth_m = f.sill_front ? f.sill_front->offset_m : 0.0;
  std::vector<double> bars, backs;
  if (f.frame_left) bars.push_back(f.frame_left->offset_m - f.reveal_left->offset_m);
  if (f.frame_right) bars.push_back(f.reveal_right->offset_m - f.frame_right->offset_m);
  if (f.frame_top) bars.push_back(f.lintel->offset_m - f.frame_top->offset_m);
  if (f.frame_bottom && !f.board) bars.push_back(f.frame_bottom->offset_m - f.sill->offset_m);
  for (const FramePlane* p : {f.frame_left, f.frame_right, f.frame_bottom, f.frame_top})
    if (p) backs.push_back(p->lo[2]);
  if (bars.empty() || backs.empty()) {
    out->reason = "no frame side face found";
    return false;
  }
  out->frame_bar_m = Quantile(bars, 0.5);
  out->frame_depth_m = f.face->offset_m - Quantile(backs, 0.5);
  if (!(out->frame_depth_m > 0)) {
    out->reason = "frame depth not positive";
    return false;
  }
  return true;
}

}  // namespace

// Roles (paper 001 5.3: reveal, sill, lintel, frame faces) and the frame's dimensions.
bool MeasureFrame(std::vector<FramePlane>* planes, const Rect& r, const RefineOptions& o,
                  OpeningRefinement* out) {
  planes->reserve(planes->size() + 4);  // room for the TLS stand-ins of FallBackToTls
  FrameRoles f = TakeReveals(planes, r, o.face_tol_m);
  if (!f.face) {
    out->reason = "planes not found: frame_face";
    return false;
  }
  const int seen = (f.reveal_left != nullptr) + (f.reveal_right != nullptr) + (f.sill != nullptr) +
                   (f.lintel != nullptr);
  if (seen < 2) {
    out->reason = "fewer than two of the reveals, sill and lintel seen";
    return false;
  }
  const std::string from_tls = FallBackToTls(planes, r, &f);
  if (!from_tls.empty()) out->reason = "partial view; from the TLS opening:" + from_tls;
  TakeFrameSides(planes, r, o, &f);
  for (FramePlane& p : *planes)
    if (p.role.empty()) p.role = "other";
  if (!FrameDimensions(f, out)) return false;
  out->ok = true;
  return true;
}

// The back edge (lowest q) of a frame side face: region growing loses the
// points whose normals blur over the edge, so every crop point within the
// plane's distance band over its extent counts. Depth noise smears the edge
// symmetrically; for a face a few centimetres deep the share of points that
// fall beyond it is about sigma * 0.4 / depth, near 1%.
double FrameBack(const std::vector<Vector3d>& local, const FramePlane& side, double q_face,
                 const RefineOptions& o, size_t* count) {
  constexpr double kBackQuantile = 0.01;
  const int a = side.axis, b = 1 - side.axis;  // side faces: axis s or z, in-plane s/z and q
  std::vector<double> q;
  for (const Vector3d& l : local)
    if (std::abs(l[a] - side.offset_m) < o.plane_distance_m && l[b] > side.lo[b] &&
        l[b] < side.hi[b] && l.z() < q_face - o.plane_distance_m && l.z() > q_face - 0.5)
      q.push_back(l.z());
  *count = q.size();
  return q.size() < 20 ? side.lo[2] : Quantile(q, kBackQuantile);
}

double DeepestBack(const std::vector<Vector3d>& local, const std::vector<const FramePlane*>& sides,
                   double q_face, const RefineOptions& o) {
  // A face seen frontally enough to sample its depth: a few hundred points.
  constexpr size_t kMinBandPoints = 150;
  std::vector<double> all;
  double deepest = 0;
  bool any = false;
  for (const FramePlane* p : sides) {
    size_t n = 0;
    const double b = FrameBack(local, *p, q_face, o, &n);
    all.push_back(b);
    if (n >= kMinBandPoints && (!any || b < deepest)) deepest = b;
    any = any || n >= kMinBandPoints;
  }
  return any ? deepest : Quantile(all, 0.5);
}

// The frame ring (reveal to frame sides, frame face back by its depth), the
// sill board and the glass; the accuracy surfaces add the reveals, sill,
// lintel and the wall face around the opening.
void BuildFrameMesh(const LocalFrame& f, const std::vector<Vector3d>& local, const RefineOptions& o,
                    OpeningRefinement* out) {
  auto get = [&](const char* role) -> const FramePlane* {
    for (const FramePlane& p : out->planes)
      if (p.role == role) return &p;
    return nullptr;
  };
  const FramePlane *rl = get("reveal_left"), *rr = get("reveal_right"), *sl = get("sill"),
                   *li = get("lintel"), *sf = get("sill_front");
  const double bar = out->frame_bar_m;
  auto side = [&](const char* role, double fallback) {
    const FramePlane* p = get(role);
    return p ? p->offset_m : fallback;
  };
  const double qf = -out->frame_offset_m, qb = qf - out->frame_depth_m;
  const double board_bottom = sf ? std::min(sf->lo[1], sl->offset_m - 0.005) : sl->offset_m;
  const Rect outer{rl->offset_m, rr->offset_m, board_bottom, li->offset_m};
  const Rect inner{side("frame_left", outer.s0 + bar), side("frame_right", outer.s1 - bar),
                   side("frame_bottom", outer.z0 + bar), side("frame_top", outer.z1 - bar)};
  TriMesh m = RingMesh(f, outer, inner, qb, qf);
  if (sf)
    m.Append(
        LocalBoxMesh(f, Rect{outer.s0, outer.s1, board_bottom, sl->offset_m}, qf, sf->offset_m));
  out->surfaces = m;
  const double qg = 0.5 * (qf + qb);
  m.Append(LocalBoxMesh(f, inner, qg - 0.5 * kGlassM, qg + 0.5 * kGlassM));
  out->mesh = m;
  // Reveal faces between the wall face and the frame face, and the wall face ring.
  TriMesh& s = out->surfaces;
  const double z0 = sl->offset_m, z1 = li->offset_m;
  s.Append(LocalQuad(f, 0, 1, outer.s0, z0, z1, qf, 0));  // axis s: (z, q)
  s.Append(LocalQuad(f, 0, -1, outer.s1, z0, z1, qf, 0));
  s.Append(LocalQuad(f, 1, -1, z1, qf, 0, outer.s0, outer.s1));  // axis z: (q, s)
  if (!sf) s.Append(LocalQuad(f, 1, 1, z0, qf, 0, outer.s0, outer.s1));
  const double M = o.margin_m;
  const Rect wall{outer.s0 - M, outer.s1 + M, z0 - M, z1 + M};
  s.Append(LocalQuad(f, 2, 1, 0, wall.s0, outer.s0, wall.z0, wall.z1));  // axis q: (s, z)
  s.Append(LocalQuad(f, 2, 1, 0, outer.s1, wall.s1, wall.z0, wall.z1));
  s.Append(LocalQuad(f, 2, 1, 0, outer.s0, outer.s1, wall.z0, sf ? board_bottom : z0));
  s.Append(LocalQuad(f, 2, 1, 0, outer.s0, outer.s1, z1, wall.z1));
  MeasureFit(f, local, s, o.fit_max_m, out);
}

}  // namespace scan2bim::pipeline::internal
