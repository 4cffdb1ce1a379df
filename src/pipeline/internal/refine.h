// Internal: the measuring steps of refine-openings shared by the window
// frame (refine_openings.cc) and door jamb (refine_jambs.cc) units.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "frame_mesh.h"
#include "scan2bim/pipeline/refine_openings.h"

namespace scan2bim::pipeline::internal {

inline double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// A plane on local `axis` facing `sign` from the local points `pts`: the
// median offset and the extents trimmed by extent_trim at either end.
FramePlane AxisPlane(const std::vector<Eigen::Vector3d>& local, const std::vector<int>& pts,
                     int axis, int sign, double extent_trim);

// Paper 001 5.2: planes by MLESAC with each normal constrained to a local
// axis (points and normals in the local frame; refine_mlesac.cc).
std::vector<FramePlane> MlesacPlanes(const std::vector<Eigen::Vector3d>& local,
                                     const std::vector<Eigen::Vector3d>& normals,
                                     const RefineOptions& o, double extent_trim);

// The local frame of opening k (origin on its host wall's face at the
// bottom-left corner, n into the room), its rectangle and the host wall's
// thickness; false when the opening has no host plane.
bool OpeningFrame(const BuildingModel& model, size_t k, LocalFrame* f, Rect* r, double* wall_t);

// The largest unassigned plane on (axis, sign) passing `pred`, given a role.
template <class Pred>
FramePlane* Take(std::vector<FramePlane>* planes, int axis, int sign, const char* role, Pred pred) {
  for (FramePlane& p : *planes)
    if (p.role.empty() && p.axis == axis && p.sign == sign && pred(p)) {
      p.role = role;
      return &p;
    }
  return nullptr;
}

// Window: roles (wall face, reveals, sill, lintel, frame faces) and dimensions.
bool MeasureFrame(std::vector<FramePlane>* planes, const Rect& r, const RefineOptions& o,
                  OpeningRefinement* out);
// The lowest q of a side face from every crop point in its distance band
// (*count of them: faces seen at grazing angles show only their front part).
double FrameBack(const std::vector<Eigen::Vector3d>& local, const FramePlane& side, double q_face,
                 const RefineOptions& o, size_t* count);
// The back of several side faces: the deepest of those with enough band
// points, else the median of all.
double DeepestBack(const std::vector<Eigen::Vector3d>& local,
                   const std::vector<const FramePlane*>& sides, double q_face,
                   const RefineOptions& o);
void BuildFrameMesh(const LocalFrame& f, const std::vector<Eigen::Vector3d>& local,
                    const RefineOptions& o, OpeningRefinement* out);

// The rebuilt surfaces' accuracy: cloud-to-mesh distances of the dense
// points (local) within fit_max_m, into out's mean, RMS and counts.
void MeasureFit(const LocalFrame& f, const std::vector<Eigen::Vector3d>& local, const TriMesh& s,
                double fit_max_m, OpeningRefinement* out);

// Door: jambs (lining faces) and head, their depth through the wall.
bool MeasureJamb(std::vector<FramePlane>* planes, const std::vector<Eigen::Vector3d>& local,
                 const Rect& r, const RefineOptions& o, OpeningRefinement* out);
void BuildJambMesh(const LocalFrame& f, const std::vector<Eigen::Vector3d>& local,
                   const RefineOptions& o, OpeningRefinement* out);

}  // namespace scan2bim::pipeline::internal
