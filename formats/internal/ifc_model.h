// Shared state of the IFC writer: the entity list, the representation
// contexts, styles and the spatial structure, with small builders for the
// geometric entities every product uses. Internal to formats/.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "ifc_step.h"
#include "scan2bim/core/building_model.h"
#include "scan2bim/core/element.h"

namespace scan2bim::formats::internal::ifc {

// One base quantity ('L' length, 'A' area, 'V' volume) or Pset property.
struct Quantity {
  const char* name;
  char kind;
  double value;
};
struct Property {
  const char* name;
  std::string type;   // IFC value type, e.g. IFCINTEGER, IFCLABEL
  std::string value;  // already encoded (Real, Str, integer digits, .T./.F.)
};

struct Writer {
  StepFile f;
  std::string seed;  // GlobalId seed (the input checksum)
  int body_ctx = 0, axis_ctx = 0;
  int origin = 0, dir_z = 0, dir_x = 0, identity = 0;  // shared points / directions / placement
  std::map<std::string, int> styles;                   // element class -> IfcSurfaceStyle
  std::vector<int> storeys, storey_placements;         // per Element::storey
  std::vector<double> storey_z;                        // storey elevations (working z)
  std::map<int, std::vector<int>> contained;           // storey -> contained product ids
  std::map<int, std::vector<int>> spaces;              // storey -> IfcSpace ids
  std::map<std::string, int> product, placement;       // element id -> product / its placement
  std::map<std::string, int> materials;                // element class -> IfcMaterial
  // Element id per model object, by index ("" when not written: unhosted openings).
  std::vector<std::string> wall_ids, slab_ids, opening_ids, room_ids;

  std::string Gid(const std::string& key) const { return Str(GlobalId(seed, key)); }
  int Point(const Eigen::Vector3d& p);
  int Point2(const Eigen::Vector2d& p);
  int Dir(const Eigen::Vector3d& d);
  // IfcAxis2Placement3D: origin o, local z and x axes ($ for the defaults).
  int Axes(const Eigen::Vector3d& o, const Eigen::Vector3d& z = Eigen::Vector3d::UnitZ(),
           const Eigen::Vector3d& x = Eigen::Vector3d::UnitX());
  // IfcLocalPlacement relative to rel_to (0: absolute).
  int Placement(int rel_to, int axes);
  // A closed IfcPolyline of a plan polygon (first point repeated).
  int ClosedPolyline(const std::vector<Eigen::Vector2d>& poly);
  // Extruded solid of a profile along local z, styled by class; returns the solid.
  int Extrusion(int profile, int position, double depth, const std::string& cls);
  // IfcShapeRepresentation in the Body context of `items`, of type `type`.
  int BodyShape(const std::string& type, const std::vector<int>& items);
  // IfcTriangulatedFaceSet of the mesh with vertices rot * (v - origin), styled by class.
  int FaceSet(const TriMesh& mesh, const Eigen::Matrix3d& rot, const Eigen::Vector3d& origin,
              const std::string& cls);
  void Style(int item, const std::string& cls);
  // IfcElementQuantity / IfcPropertySet with IfcRelDefinesByProperties.
  void Quantities(int product, const std::string& key, const std::string& qto,
                  const std::vector<Quantity>& q);
  void Properties(int product, const std::string& key, const std::string& pset,
                  const std::vector<Property>& p);
};

// Encoded property values.
Property IntProp(const char* name, long long v);
Property RealProp(const char* name, const char* type, double v);
Property TextProp(const char* name, const char* type, const std::string& v);
Property BoolProp(const char* name, bool v);

// Project, units, contexts, site, building, storeys (elevations from the
// elements), class styles.
void WriteSpatialStructure(Writer* w, const BuildingModel& model,
                           const std::vector<Element>& elements, const std::string& name);
// Products per element (ifc_elements.cc).
void WriteWall(Writer* w, const BuildingModel& model, const Element& e, const Wall& wall);
void WriteSlab(Writer* w, const BuildingModel& model, const Element& e, const Slab& slab);
void WriteOpening(Writer* w, const BuildingModel& model, const Element& e, const Opening& o);
void WriteSpace(Writer* w, const BuildingModel& model, const Element& e, const Room& room);
// IfcRelConnectsPathElements between walls whose axis ends meet.
void WriteWallJoins(Writer* w, const BuildingModel& model, const std::vector<Element>& elements);
// IfcRelSpaceBoundary (first level) between each space and the walls, doors,
// windows, floor slab and ceiling bounding it (ifc_boundaries.cc).
void WriteSpaceBoundaries(Writer* w, const BuildingModel& model);
// Containment and aggregation relations collected while writing products.
void WriteSpatialRelations(Writer* w);

}  // namespace scan2bim::formats::internal::ifc
