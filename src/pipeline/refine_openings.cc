// refine-openings: per window, dense points around it -> ICP onto the TLS
// points -> local frame from the wall face's mean plane -> region-growing
// planes snapped to the local axes -> roles -> frame dimensions -> closed mesh.
#include "scan2bim/pipeline/refine_openings.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "internal/frame_mesh.h"
#include "internal/refine.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/options.h"
#include "scan2bim/registration/register.h"
#include "scan2bim/stages/detect_planes.h"
#include "scan2bim/stages/preprocess.h"

namespace scan2bim {
namespace {

using Eigen::Matrix4d;
using Eigen::Vector3d;
using Eigen::Vector3f;
using pipeline::internal::LocalFrame;
using pipeline::internal::Quantile;
using pipeline::internal::Rect;
// Robust extents of a plane's inliers: this share is trimmed at either end
// (noise and stray points at a face's edges).
constexpr double kExtentTrim = 0.02;

struct Crop {
  std::vector<Vector3d> local;  // dense points in the local frame
  PointCloud cloud;             // the same points in the working frame, with origins
};

// Dense points inside the box around the opening (local frame), from every cloud.
Crop CropDense(const std::vector<PointCloud>& dense, const LocalFrame& f, const Rect& r,
               double wall_t, const RefineOptions& o, const Matrix4d& T) {
  Crop c;
  for (const PointCloud& pc : dense) {
    const int base = static_cast<int>(c.cloud.sensor_origins.size());
    for (const Vector3f& so : pc.sensor_origins)
      c.cloud.sensor_origins.push_back(
          (T.topLeftCorner<3, 3>() * so.cast<double>() + T.topRightCorner<3, 1>()).cast<float>());
    for (size_t i = 0; i < pc.points.size(); ++i) {
      const Vector3d w =
          T.topLeftCorner<3, 3>() * pc.points[i].cast<double>() + T.topRightCorner<3, 1>();
      const Vector3d l = f.ToLocal(w);
      if (l.x() < r.s0 - o.margin_m || l.x() > r.s1 + o.margin_m || l.y() < r.z0 - o.margin_m ||
          l.y() > r.z1 + o.margin_m || l.z() > o.front_m || l.z() < -wall_t - o.back_m)
        continue;
      c.local.push_back(l);
      c.cloud.points.push_back(w.cast<float>());
      if (!pc.origin_index.empty()) c.cloud.origin_index.push_back(base + pc.origin_index[i]);
    }
  }
  if (c.cloud.origin_index.size() != c.cloud.points.size()) c.cloud.origin_index.clear();
  return c;
}

// The wall face's mean plane from dense points near q = 0 outside the
// opening: n horizontal (walls are vertical), origin moved onto it.
void FitWallFace(const Crop& c, const Rect& r, double tol, LocalFrame* f) {
  Vector3d mean = Vector3d::Zero();
  std::vector<Vector3d> pts;
  for (const Vector3d& l : c.local) {
    const bool outside =
        l.x() < r.s0 - tol || l.x() > r.s1 + tol || l.y() < r.z0 - tol || l.y() > r.z1 + tol;
    if (outside && std::abs(l.z()) < tol) pts.push_back(f->ToWorld(l.x(), l.y(), l.z()));
  }
  if (pts.size() < 50) return;
  for (const Vector3d& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const Vector3d& p : pts) C += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  Vector3d n = es.eigenvectors().col(0);
  n.z() = 0;
  if (n.norm() < 0.5) return;
  n.normalize();
  if (n.dot(f->n) < 0) n = -n;
  const Vector3d o = f->origin + (n.dot(mean - f->origin)) * n;
  f->n = n;
  f->u = Vector3d(-n.y(), n.x(), 0);  // u x z = n
  f->origin = o;
}

// Planes of the crop on the local axes: region growing (the planes stage)
// snapped onto them, or MLESAC constrained to them (refine_planes).
std::vector<FramePlane> SnappedPlanes(const Crop& c, const LocalFrame& f, const RefineOptions& o) {
  PreprocessOptions pre;
  pre.voxel_size_m = o.voxel_m;
  pre.viewpoints.virtual_viewpoints = false;
  const WorkingCloud wc = Preprocess(c.cloud, Frame(), pre);
  std::vector<Vector3d> local;
  for (const Vector3f& p : wc.points) local.push_back(f.ToLocal(p.cast<double>()));
  std::vector<FramePlane> out;
  if (o.planes == "mlesac") {
    std::vector<Vector3d> normals;
    for (const Vector3f& nf : wc.normals) {
      const Vector3d n = nf.cast<double>();
      normals.emplace_back(n.dot(f.u), n.z(), n.dot(f.n));
    }
    out = pipeline::internal::MlesacPlanes(local, normals, o, kExtentTrim);
  } else {
    PlaneOptions po;
    po.max_distance_m = o.plane_distance_m;
    po.max_angle_deg = o.plane_angle_deg;
    po.min_points = o.plane_min_points;
    po.merge_distance_m = 0.5 * o.min_step_m;
    po.merge_gap_m = 0.1;
    po.range_noise_per_m2 = 0;
    po.label_k_sigma = 0;
    po.merge_k_sigma = 0;
    po.noise_min_sigma_m = 0.0005;
    const double cos_snap = std::cos(Radians(o.snap_deg));
    for (const Plane& p : DetectPlanes(wc, po)) {
      const Vector3d nl(p.normal.dot(f.u), p.normal.z(), p.normal.dot(f.n));
      int axis = 0;
      for (int k = 1; k < 3; ++k)
        if (std::abs(nl[k]) > std::abs(nl[axis])) axis = k;
      if (std::abs(nl[axis]) < cos_snap) continue;
      out.push_back(pipeline::internal::AxisPlane(local, p.inliers, axis, nl[axis] > 0 ? 1 : -1,
                                                  kExtentTrim));
    }
  }
  std::sort(out.begin(), out.end(),
            [](const FramePlane& a, const FramePlane& b) { return a.points > b.points; });
  return out;
}

// Fewest dense points around an opening that count as covering it.
constexpr size_t kMinDensePoints = 1000;
// Local ICP of a crop onto the TLS around the opening: a robust kernel and
// overlap distance at Kinect v2 noise (a few mm), iterations enough from 1-2
// cm off (the coarse search's fine cell), fewest TLS points to align to.
constexpr double kIcpRobustM = 0.005, kIcpOverlapM = 0.02;
constexpr int kIcpIterations = 40;
constexpr size_t kMinTlsPoints = 100;

// ICP of the crop onto the TLS points around the opening (res: the motion and
// its residual); the crop taken again after it.
void RegisterCrop(const std::vector<Vector3f>& tls, const std::vector<PointCloud>& dense,
                  const LocalFrame& f, const Rect& rect, double wall_t, const Opening& op,
                  const RefineOptions& o, Crop* crop, OpeningRefinement* res) {
  std::vector<Vector3f> tgt;
  for (const Vector3f& p : tls) {
    const Vector3d l = f.ToLocal(p.cast<double>());
    if (l.x() > -o.margin_m && l.x() < op.width_m + o.margin_m && l.y() > -o.margin_m &&
        l.y() < op.height_m + o.margin_m && l.z() < o.front_m && l.z() > -wall_t - o.back_m)
      tgt.push_back(p);
  }
  if (tgt.size() < kMinTlsPoints) return;
  RegistrationOptions ro;
  ro.icp_start_dist_m = o.icp_start_dist_m;
  ro.icp_min_dist_m = o.icp_min_dist_m;
  ro.robust_k_m = kIcpRobustM;
  ro.overlap_dist_m = kIcpOverlapM;
  ro.icp_max_iterations = kIcpIterations;
  const LocalAlignment a = AlignLocal(crop->cloud.points, tgt, Matrix4d::Identity(), ro);
  res->registration = a.T;
  res->reg_rms_m = a.rms_m;
  res->reg_overlap = a.overlap;
  res->reg_iterations = a.iterations;
  res->reg_shift_m = a.T.topRightCorner<3, 1>().norm();
  res->reg_angle_deg =
      Degrees(Eigen::AngleAxisd(Eigen::Matrix3d(a.T.topLeftCorner<3, 3>())).angle());
  *crop = CropDense(dense, f, rect, wall_t, o, a.T);
}

// The roles and dimensions of a door's jambs or a window's frame (for a
// window also the frame's back edge from every point on its side faces).
bool MeasureOpening(bool door, const Crop& crop, const Rect& rect, const RefineOptions& o,
                    OpeningRefinement* res) {
  if (door) return pipeline::internal::MeasureJamb(&res->planes, crop.local, rect, o, res);
  if (!pipeline::internal::MeasureFrame(&res->planes, rect, o, res)) return false;
  std::vector<const FramePlane*> sides;
  for (const FramePlane& p : res->planes)
    if (p.role.rfind("frame_", 0) == 0 && p.role != "frame_face") sides.push_back(&p);
  res->frame_depth_m = -res->frame_offset_m -
                       pipeline::internal::DeepestBack(crop.local, sides, -res->frame_offset_m, o);
  return true;
}

}  // namespace

void RefineOptions::Check() const {
  CheckOptionRanges("refine-openings", *this);
  if (icp_start_dist_m < icp_min_dist_m)
    throw Error("refine-openings", "", "refine_icp_start_dist_m must be >= refine_icp_min_dist_m");
}

std::vector<OpeningRefinement> RefineOpenings(BuildingModel* model,
                                              const std::vector<Vector3f>& tls,
                                              const std::vector<PointCloud>& dense,
                                              const RefineOptions& o) {
  o.Check();
  std::vector<OpeningRefinement> results;
  for (size_t k = 0; k < model->openings.size(); ++k) {
    Opening& op = model->openings[k];
    const bool door = op.cls == PointClass::kDoor;
    LocalFrame f;
    Rect rect;
    double wall_t = 0;
    if (!pipeline::internal::OpeningFrame(*model, k, &f, &rect, &wall_t)) continue;
    OpeningRefinement res;
    res.opening = static_cast<int>(k);
    Crop crop = CropDense(dense, f, rect, wall_t, o, Matrix4d::Identity());
    res.dense_points = crop.local.size();
    if (crop.local.size() < kMinDensePoints) continue;  // not covered by a dense cloud
    if (o.icp) RegisterCrop(tls, dense, f, rect, wall_t, op, o, &crop, &res);
    FitWallFace(crop, rect, o.face_tol_m, &f);
    for (size_t i = 0; i < crop.local.size(); ++i)
      crop.local[i] = f.ToLocal(crop.cloud.points[i].cast<double>());
    res.origin = f.origin;
    res.u = f.u;
    res.n = f.n;
    res.reveal_depth_m = wall_t;
    res.planes = SnappedPlanes(crop, f, o);
    if (!MeasureOpening(door, crop, rect, o, &res)) {
      LogInfo("refine-openings: opening " + std::to_string(k) + " not refined: " + res.reason);
      results.push_back(res);
      continue;
    }
    if (door)
      pipeline::internal::BuildJambMesh(f, crop.local, o, &res);
    else
      pipeline::internal::BuildFrameMesh(f, crop.local, o, &res);
    op.mesh = res.mesh;
    results.push_back(res);
  }
  return results;
}

namespace pipeline::internal {

void MeasureFit(const LocalFrame& f, const std::vector<Vector3d>& local, const TriMesh& s,
                double fit_max_m, OpeningRefinement* out) {
  std::vector<Vector3d> world;
  world.reserve(local.size());
  for (const Vector3d& l : local) world.push_back(f.ToWorld(l.x(), l.y(), l.z()));
  const MeshDistance d = CloudToMesh(world, s, fit_max_m);
  out->mean_m = d.mean_m;
  out->rms_m = d.rms_m;
  out->fit_points = d.points;
  out->outliers = d.outliers;
}

bool OpeningFrame(const BuildingModel& model, size_t k, LocalFrame* f, Rect* r, double* wall_t) {
  const Opening& op = model.openings[k];
  const Plane* host = nullptr;
  for (const Plane& p : model.planes)
    if (p.id == op.host_plane) host = &p;
  if (!host) return false;
  // A wall of unknown thickness (one face seen): a typical interior wall.
  constexpr double kDefaultWallM = 0.15;
  *wall_t = op.host_wall >= 0 ? model.walls[op.host_wall].thickness_m : kDefaultWallM;
  f->n = Vector3d(host->normal.x(), host->normal.y(), 0).normalized();
  f->u = Vector3d(-f->n.y(), f->n.x(), 0);
  const Vector3d on_face = op.center + (host->offset - host->normal.dot(op.center)) * host->normal;
  f->origin = on_face - 0.5 * op.width_m * f->u - Vector3d(0, 0, 0.5 * op.height_m);
  *r = Rect{0, op.width_m, 0, op.height_m};
  return true;
}

}  // namespace pipeline::internal

nlohmann::json OpeningRefinement::ToJson() const {
  nlohmann::json planes_j = nlohmann::json::array();
  static const char* kAxis[] = {"s", "z", "q"};
  for (const FramePlane& p : planes)
    planes_j.push_back({{"role", p.role},
                        {"from_tls", p.from_tls},
                        {"axis", kAxis[p.axis]},
                        {"sign", p.sign},
                        {"offset_m", p.offset_m},
                        {"points", p.points},
                        {"lo", {p.lo[0], p.lo[1], p.lo[2]}},
                        {"hi", {p.hi[0], p.hi[1], p.hi[2]}}});
  nlohmann::json T = nlohmann::json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T.push_back(registration(r, c));
  return {{"opening", opening},
          {"ok", ok},
          {"reason", reason},
          {"dense_points", dense_points},
          {"registration",
           {{"transform", T},
            {"rms_m", reg_rms_m},
            {"overlap", reg_overlap},
            {"shift_m", reg_shift_m},
            {"angle_deg", reg_angle_deg},
            {"iterations", reg_iterations}}},
          {"local_frame",
           {{"origin", {origin.x(), origin.y(), origin.z()}},
            {"u", {u.x(), u.y(), u.z()}},
            {"n", {n.x(), n.y(), n.z()}}}},
          {"width_m", width_m},
          {"height_m", height_m},
          {"frame_bar_m", frame_bar_m},
          {"frame_depth_m", frame_depth_m},
          {"frame_offset_m", frame_offset_m},
          {"reveal_depth_m", reveal_depth_m},
          {"sill_depth_m", sill_depth_m},
          {"cloud_to_mesh_mean_mm", 1000 * mean_m},
          {"cloud_to_mesh_rms_mm", 1000 * rms_m},
          {"fit_points", fit_points},
          {"outliers", outliers},
          {"planes", planes_j}};
}

}  // namespace scan2bim
