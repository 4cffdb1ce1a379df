// Writing the building model: OBJ + MTL and glTF 2.0 (.gltf / .glb).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "scan2bim/core/element.h"

namespace scan2bim {

// One `o`/`g` group per element named by its id, one material per class
// (model.mtl beside the OBJ). Vertices are `to_output * v`; the header comment
// `# model_origin_m X Y Z` gives origin_m (vertex + origin_m = input position,
// metres: Frame::ModelOriginM). Atomic.
void WriteObj(const std::string& path, const std::vector<Element>& elements,
              const Eigen::Matrix3d& to_output,
              const Eigen::Vector3d& origin_m = Eigen::Vector3d::Zero());

// glTF 2.0: node tree building -> storey -> room -> elements, node names =
// element ids, extras with class, id, host, rooms and dimensions; one mesh per
// element with a per-vertex _FEATURE_ID_0 (EXT_mesh_features) pointing into an
// EXT_structural_metadata property table of the elements; one material per
// class. Vertices are `to_output * v` (pass the z-up -> y-up map for glTF's
// convention). binary: .glb, else .gltf with an embedded buffer. A non-null
// `frame` goes to asset.extras.scan2bim_frame (how vertices map to the
// input's coordinates). Atomic.
void WriteGltf(const std::string& path, const std::vector<Element>& elements,
               const Eigen::Matrix3d& to_output, bool binary,
               const nlohmann::json& frame = nullptr);

}  // namespace scan2bim

namespace scan2bim {

// Face class codes of the OpenMesh model: PointClass values (1 floor, 2
// ceiling, 3 wall, 4 door, 5 window) and 6 for room volumes.
int ElementClassCode(const std::string& cls);

// The whole building as one OpenMesh triangle mesh in OpenMesh's native .om
// format, with persistent per-face properties "element" (the element index)
// and "class" (ElementClassCode). Vertices are `to_output * v`; the persistent
// mesh property "model_origin_m" (OpenMesh::Vec3d) gives origin_m, as the OBJ
// header does (vertex + origin_m = input position, metres). Atomic.
void WriteOpenMesh(const std::string& path, const std::vector<Element>& elements,
                   const Eigen::Matrix3d& to_output,
                   const Eigen::Vector3d& origin_m = Eigen::Vector3d::Zero());

}  // namespace scan2bim
