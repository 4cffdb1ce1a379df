// Stage "refine-openings" (paper 001 sections 4-5): dense close-range clouds
// (Kinect v2) of window frames registered onto the TLS cloud by ICP, planes
// by the planes stage's region growing, snapped to the opening's local axes
// (orthogonality), classified as wall face / reveal / sill / lintel / frame
// faces; the frame is rebuilt as a closed mesh that replaces the opening's
// mesh, with its cloud-to-mesh accuracy.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scan2bim/core/building_model.h"
#include "scan2bim/core/mesh.h"
#include "scan2bim/core/option_range.h"
#include "scan2bim/core/point_cloud.h"

namespace scan2bim {

struct RefineOptions {
  double margin_m = 0.25;
  double front_m = 0.3;
  double back_m = 0.25;
  double voxel_m = 0.004;
  bool icp = true;
  double icp_start_dist_m = 0.03;
  double icp_min_dist_m = 0.008;
  double plane_distance_m = 0.005;
  double plane_angle_deg = 15.0;
  int plane_min_points = 40;
  double snap_deg = 15.0;
  std::string planes = "region";
  double face_tol_m = 0.015;
  double min_step_m = 0.008;
  double fit_max_m = 0.02;
  std::string align = "auto";
  double align_cell_m = 0.04;
  double align_min_score = 0.5;
  double align_max_tilt_deg = 45.0;
  double pairs_max_rms_m = 0.03;
  template <class V>
  void Visit(V& v) {
    v("refine_margin_m", margin_m, Gt(0), "dense points kept this far around the opening (metres)");
    v("refine_front_m", front_m, Gt(0),
      "... and this far in front of the wall face, for sill boards (metres)");
    v("refine_back_m", back_m, Ge(0),
      "... and this far behind the wall's far face; one-sided walls get 15 cm (metres)");
    v("refine_voxel_m", voxel_m, Gt(0),
      "voxel resampling of the dense cloud (metres; the paper: 2 mm, Kinect v2 ~3 mm)");
    v("refine_icp", icp, "refine the given pose of each dense cloud by ICP onto the TLS points");
    v("refine_icp_start_dist_m", icp_start_dist_m, Gt(0),
      "ICP first correspondence distance, small: the given pose is close (metres)");
    v("refine_icp_min_dist_m", icp_min_dist_m, Gt(0),
      "ICP smallest correspondence distance (metres)");
    v("refine_plane_distance_m", plane_distance_m, Gt(0),
      "plane growing: point-to-plane distance, about the Kinect v2 noise (metres)");
    v("refine_plane_angle_deg", plane_angle_deg, Gt(0).Lt(90),
      "plane growing: normal deviation (degrees)");
    v("refine_plane_min_points", plane_min_points, Ge(3),
      "smallest plane kept (points; a 2 cm face at 4 mm voxels)");
    v("refine_snap_deg", snap_deg, Gt(0).Lt(45),
      "planes within this of a local axis are snapped onto it (degrees)");
    v("refine_planes", planes, OneOf({"region", "mlesac"}),
      "frame planes by region growing snapped onto the local axes, or by MLESAC with each normal "
      "on a local axis (paper 001 5.2)");
    v("refine_face_tol_m", face_tol_m, Gt(0),
      "a plane this close to the wall face touches it (metres)");
    v("refine_min_step_m", min_step_m, Gt(0),
      "reveal and frame side faces at least this far apart (metres)");
    v("refine_fit_max_m", fit_max_m, Gt(0),
      "points farther from the mesh are outliers of the accuracy (metres)");
    v("refine_align", align, OneOf({"auto", "given", "coarse"}),
      "pose of each dense cloud before ICP: auto (coarse search, the given pose kept when it "
      "scores as well or nothing else matches), given, coarse (the searched pose always)");
    v("refine_align_cell_m", align_cell_m, Gt(0),
      "coarse search: wall-plane depth image cell; refined at half of it (metres)");
    v("refine_align_min_score", align_min_score, Gt(0).Le(1),
      "coarse search: smallest depth agreement with the TLS around an opening accepted");
    v("refine_align_max_tilt_deg", align_max_tilt_deg, Gt(0).Lt(90),
      "coarse search: the given pose's up axis is within this of the true up (degrees)");
    v("refine_pairs_max_rms_m", pairs_max_rms_m, Gt(0),
      "largest RMS residual of the correspondences' rigid fit accepted (metres)");
  }
  void Check() const;
};

// One plane of a refined opening, in its local frame (axis 0 = s along the
// wall, 1 = z up, 2 = q into the room; offset along that axis).
struct FramePlane {
  std::string role;  // wall_face, reveal_left/right, sill, lintel, frame_face,
                     // frame_left/right/bottom/top, sill_front, other
  int axis = 0, sign = 1;
  double offset_m = 0;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};  // robust extent of the inliers
  size_t points = 0;
  bool from_tls = false;  // not seen: the TLS opening's edge stands in
};

struct OpeningRefinement {
  int opening = -1;  // index into BuildingModel::openings
  bool ok = false;
  std::string reason;  // why it was not refined
  size_t dense_points = 0;
  // Registration of the dense points (source -> working frame).
  Eigen::Matrix4d registration = Eigen::Matrix4d::Identity();
  double reg_rms_m = 0, reg_overlap = 0, reg_shift_m = 0, reg_angle_deg = 0;
  int reg_iterations = 0;
  // Local frame: origin on the wall face at the opening's bottom-left corner.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(), u = Eigen::Vector3d::UnitX(),
                  n = Eigen::Vector3d::UnitY();
  double width_m = 0, height_m = 0;  // reveal to reveal, sill (top) to lintel
  double frame_bar_m = 0, frame_depth_m = 0,
         frame_offset_m = 0;  // offset: frame face behind the wall face
  double reveal_depth_m = 0;  // the host wall's thickness (the far side is not seen)
  double sill_depth_m = 0;    // sill board in front of the wall face (0 = none seen)
  std::vector<FramePlane> planes;
  double mean_m = 0, rms_m = 0;  // signed cloud-to-mesh distance of the dense points
  size_t fit_points = 0, outliers = 0;
  TriMesh mesh;      // the element's new mesh (frame ring, sill board, glass), working frame
  TriMesh surfaces;  // the measured surfaces (mesh + reveal faces) the accuracy is taken on
  nlohmann::json ToJson() const;
};

// How a dense cloud's pose (cloud as read -> working frame) was found before ICP.
struct DensePose {
  std::string file;
  std::string method = "given";  // given, coarse, correspondences
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  // Coarse search: agreement in [-1, 1] of the cloud's wall-plane depth image
  // with the TLS one around `opening` (weighted: wall face and relief halves).
  double score = 0, given_score = 0;
  int opening = -1;
  double shift_m = 0, angle_deg = 0;  // of T
  size_t pairs = 0;
  double pairs_rms_m = 0, pairs_max_m = 0;
  nlohmann::json ToJson() const;
};

// The coarse pose of one dense cloud (working frame, near its given pose's
// up axis): its wall plane and in-plane axes (from reveal / sill normals)
// turned onto each opening's wall, the in-plane shift by a depth-image search
// against the TLS points; throws Error("refine-openings", file, ...) when no
// opening matches (options.align = "given": the identity, no search).
DensePose AlignDense(const PointCloud& dense, const std::string& file, const BuildingModel& model,
                     const std::vector<Eigen::Vector3f>& tls, const RefineOptions& options);

// The pose from >= 4 point pairs dense -> TLS (working frame) by a rigid
// Umeyama fit; throws Error("refine-openings", file, ...) when they are too
// few, collinear or fit worse than options.pairs_max_rms_m.
DensePose PoseFromPairs(const std::vector<Eigen::Vector3d>& src,
                        const std::vector<Eigen::Vector3d>& dst, const std::string& file,
                        const RefineOptions& options);

// `dense`: close-range clouds in the working frame (metres, z up); `tls`:
// the TLS points in the working frame (the ICP target). Refines every window
// of `model` that the dense points cover; refined openings get the new mesh.
std::vector<OpeningRefinement> RefineOpenings(BuildingModel* model,
                                              const std::vector<Eigen::Vector3f>& tls,
                                              const std::vector<PointCloud>& dense,
                                              const RefineOptions& options);

}  // namespace scan2bim

namespace scan2bim {

struct ConvertOptions;

// The command: re-runs the conversion recorded in MODEL_DIR/report.json (its
// input and resolved options; deterministic, so the same model), reads the
// dense clouds (in the TLS input's coordinates: the given pose), poses each
// (`correspondences`: a file of point pairs as scan2bim register's, FROM =
// dense cloud number from 1, TO = 0 the TLS input; clouds without pairs get
// AlignDense), refines the openings they cover and writes every output of
// convert into out_dir plus refine.json (per cloud: pose method and score;
// per opening: registration, planes with roles, dimensions, cloud-to-mesh
// accuracy). Returns refine.json's document.
nlohmann::json RefineModelDir(const std::string& model_dir, const std::vector<std::string>& dense,
                              const std::string& out_dir, const RefineOptions& options,
                              const std::string& correspondences = "");

}  // namespace scan2bim
