// IFC products of the model's elements: walls, slabs and coverings, openings
// with their doors and windows, spaces; wall joins.
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "internal/ifc_model.h"

namespace scan2bim::formats::internal::ifc {
namespace {

// Openings reach this far out of both wall faces so that they cut cleanly.
constexpr double kOpeningMarginM = 0.01;
// Wall axis ends this much beyond half the two thicknesses still join.
constexpr double kJoinSlackM = 0.05;
const char* const kEvidencePset = "Scan2BIM_Detection";

// Class -> IFC entity, predefined type and base quantity set.
struct ClassSpec {
  const char* cls;
  const char* entity;
  const char* predefined;
  const char* qto;
};
const ClassSpec kClasses[] = {
    {"wall", "IFCWALL", ".STANDARD.", "Qto_WallBaseQuantities"},
    {"floor", "IFCSLAB", ".FLOOR.", "Qto_SlabBaseQuantities"},
    {"ceiling", "IFCCOVERING", ".CEILING.", "Qto_CoveringBaseQuantities"},
    {"door", "IFCDOOR", ".DOOR.", "Qto_DoorBaseQuantities"},
    {"window", "IFCWINDOW", ".WINDOW.", "Qto_WindowBaseQuantities"},
    {"room", "IFCSPACE", ".SPACE.", "Qto_SpaceBaseQuantities"},
};

const ClassSpec& Spec(const std::string& cls) {
  for (const ClassSpec& c : kClasses)
    if (cls == c.cls) return c;
  return kClasses[0];
}

double Prop(const Element& e, const char* name) { return e.props.value(name, 0.0); }

const Plane* FindPlane(const BuildingModel& m, int id) {
  if (id >= 0 && id < static_cast<int>(m.planes.size()) && m.planes[id].id == id)
    return &m.planes[id];
  for (const Plane& p : m.planes)
    if (p.id == id) return &p;
  return nullptr;
}

// Placement of an element in its storey: origin o (working frame), x axis along u.
int StoreyPlacement(Writer* w, int storey, const Eigen::Vector3d& o, const Eigen::Vector2d& u) {
  Eigen::Vector3d local = o - Eigen::Vector3d(0, 0, w->storey_z[storey]);
  return w->Placement(w->storey_placements[storey],
                      w->Axes(local, Eigen::Vector3d::UnitZ(), {u.x(), u.y(), 0.0}));
}

int Shape(Writer* w, const std::vector<int>& reps) {
  return w->f.Add("IFCPRODUCTDEFINITIONSHAPE", "$,$," + RefList(reps));
}

// An area profile: rectangle centred at c, or a closed plan polygon.
int Rectangle(Writer* w, const Eigen::Vector2d& c, double dx, double dy) {
  int pos = w->f.Add("IFCAXIS2PLACEMENT2D", Ref(w->Point2(c)) + ",$");
  return w->f.Add("IFCRECTANGLEPROFILEDEF",
                  ".AREA.,$," + Ref(pos) + "," + Real(dx) + "," + Real(dy));
}
int PolygonProfile(Writer* w, const std::vector<Eigen::Vector2d>& poly) {
  return w->f.Add("IFCARBITRARYCLOSEDPROFILEDEF", ".AREA.,$," + Ref(w->ClosedPolyline(poly)));
}

// The product entity: GlobalId, Name, placement, shape, Tag (= Name), then `tail`.
int Product(Writer* w, const Element& e, const std::string& key, int placement, int shape,
            const std::string& tail) {
  const ClassSpec& c = Spec(e.cls);
  int id = w->f.Add(c.entity, w->Gid(key) + ",$," + Str(e.id) + ",$,$," + Ref(placement) + "," +
                                  (shape ? Ref(shape) : "$") + "," + tail);
  w->product[e.id] = id;
  w->placement[e.id] = placement;
  if (e.cls != "room") w->contained[e.storey].push_back(id);
  return id;
}

void LayerThickness(Writer* w, const Element& e, int product, double t) {
  int& mat = w->materials[e.cls];
  if (!mat) mat = w->f.Add("IFCMATERIAL", Str(e.cls) + ",$,$");
  int layer = w->f.Add("IFCMATERIALLAYER", Ref(mat) + "," + Real(t) + ",$,'Core',$,$,$");
  int set = w->f.Add("IFCMATERIALLAYERSET", "(" + Ref(layer) + ")," + Str(e.id) + ",$");
  // The axis is the wall's mid-thickness: the layer starts half a thickness to its right.
  int usage = w->f.Add("IFCMATERIALLAYERSETUSAGE",
                       Ref(set) + ",.AXIS2.,.POSITIVE.," + Real(-0.5 * t) + ",$");
  w->f.Add("IFCRELASSOCIATESMATERIAL",
           w->Gid("material:" + e.id) + ",$,$,$,(" + Ref(product) + ")," + Ref(usage));
}

}  // namespace

void WriteWall(Writer* w, const BuildingModel& model, const Element& e, const Wall& wall) {
  const double len = wall.length(), t = wall.thickness_m, h = wall.top_z - wall.bottom_z;
  const Eigen::Vector2d u =
      len > 0 ? Eigen::Vector2d((wall.end - wall.start) / len) : Eigen::Vector2d::UnitX();
  int pl = StoreyPlacement(w, e.storey, {wall.start.x(), wall.start.y(), wall.bottom_z}, u);
  int poly = w->f.Add("IFCPOLYLINE", RefList({w->Point2({0, 0}), w->Point2({len, 0})}));
  int axis = w->f.Add("IFCSHAPEREPRESENTATION",
                      Ref(w->axis_ctx) + ",'Axis','Curve2D',(" + Ref(poly) + ")");
  std::vector<int> reps = {axis};
  if (len > 0 && t > 0 && h > 0) {  // IFC profile sizes and depths must be positive
    int solid = w->Extrusion(Rectangle(w, {0.5 * len, 0.0}, len, t), w->identity, h, "wall");
    reps.push_back(w->BodyShape("SweptSolid", {solid}));
  }
  int id = Product(w, e, e.id, pl, Shape(w, reps), Str(e.id) + "," + Spec("wall").predefined);
  LayerThickness(w, e, id, t);
  const double gross = Prop(e, "length") * Prop(e, "height"), net = gross - Prop(e, "opening_area");
  w->Quantities(id, e.id, Spec("wall").qto,
                {{"Length", 'L', Prop(e, "length")},
                 {"Width", 'L', Prop(e, "thickness")},
                 {"Height", 'L', Prop(e, "height")},
                 {"GrossSideArea", 'A', gross},
                 {"NetSideArea", 'A', net},
                 {"GrossVolume", 'V', gross * Prop(e, "thickness")},
                 {"NetVolume", 'V', net * Prop(e, "thickness")}});
  long long points = 0;
  for (int p : wall.planes)
    if (const Plane* pl_ = FindPlane(model, p))
      points += static_cast<long long>(pl_->inliers.size());
  const Plane* face = FindPlane(model, wall.face_plane);
  w->Properties(id, e.id, kEvidencePset,
                {TextProp("ElementId", "IFCIDENTIFIER", e.id), IntProp("WorkingPoints", points),
                 IntProp("Planes", static_cast<long long>(wall.planes.size())),
                 RealProp("PlaneRMS", "IFCLENGTHMEASURE", face ? face->rms_m : 0.0),
                 BoolProp("ThicknessMeasured", wall.thickness_measured),
                 RealProp("FaceLength", "IFCLENGTHMEASURE", wall.face_length_m)});
}

void WriteSlab(Writer* w, const BuildingModel& model, const Element& e, const Slab& slab) {
  const bool floor = slab.cls == PointClass::kFloor;
  const double t = slab.thickness_m, bottom = floor ? slab.z - t : slab.z;
  int pl = StoreyPlacement(w, e.storey, {0.0, 0.0, bottom}, Eigen::Vector2d::UnitX());
  int shape = 0;
  if (slab.polygon.size() >= 3 && t > 0) {
    int solid = w->Extrusion(PolygonProfile(w, slab.polygon), w->identity, t, e.cls);
    shape = Shape(w, {w->BodyShape("SweptSolid", {solid})});
  }
  const ClassSpec& c = Spec(e.cls);
  int id = Product(w, e, e.id, pl, shape, Str(e.id) + "," + c.predefined);
  const double area = Prop(e, "area");
  std::vector<Quantity> q = {
      {"Width", 'L', Prop(e, "thickness")}, {"GrossArea", 'A', area}, {"NetArea", 'A', area}};
  if (floor) {
    q.push_back({"GrossVolume", 'V', area * Prop(e, "thickness")});
    q.push_back({"NetVolume", 'V', area * Prop(e, "thickness")});
  }
  w->Quantities(id, e.id, c.qto, q);
  const Plane* p = FindPlane(model, slab.plane);
  std::vector<Property> props = {TextProp("ElementId", "IFCIDENTIFIER", e.id),
                                 BoolProp("Inferred", p == nullptr)};
  if (p) {
    props.push_back(IntProp("WorkingPoints", static_cast<long long>(p->inliers.size())));
    props.push_back(RealProp("PlaneRMS", "IFCLENGTHMEASURE", p->rms_m));
  }
  w->Properties(id, e.id, kEvidencePset, props);
}

void WriteOpening(Writer* w, const BuildingModel& model, const Element& e, const Opening& o) {
  const Wall& wall = model.walls.at(o.host_wall);
  const double len = wall.length(), t = wall.thickness_m;
  const Eigen::Vector2d u =
      len > 0 ? Eigen::Vector2d((wall.end - wall.start) / len) : Eigen::Vector2d::UnitX();
  const double x0 = (o.center.head<2>() - wall.start).dot(u) - 0.5 * o.width_m;
  // The opening, placed in its wall: x along the axis, z up from the wall base.
  int pl = w->Placement(w->placement.at(e.host), w->Axes({x0, 0.0, o.bottom_m}));
  int pos = w->Axes({0.0, 0.5 * t + kOpeningMarginM, 0.0}, -Eigen::Vector3d::UnitY(),
                    Eigen::Vector3d::UnitX());
  int prof = Rectangle(w, {0.5 * o.width_m, 0.5 * o.height_m}, o.width_m, o.height_m);
  int solid = w->Extrusion(prof, pos, t + 2 * kOpeningMarginM, "opening");
  int opening =
      w->f.Add("IFCOPENINGELEMENT",
               w->Gid("opening:" + e.id) + ",$," + Str("opening of " + e.id) + ",$,$," + Ref(pl) +
                   "," + Ref(Shape(w, {w->BodyShape("SweptSolid", {solid})})) + ",$,.OPENING.");
  w->f.Add("IFCRELVOIDSELEMENT",
           w->Gid("voids:" + e.id) + ",$,$,$," + Ref(w->product.at(e.host)) + "," + Ref(opening));
  // The door leaf / window frame mesh in the opening's axes.
  Eigen::Matrix3d rot;
  rot.row(0) = Eigen::Vector3d(u.x(), u.y(), 0.0);
  rot.row(1) = Eigen::Vector3d(-u.y(), u.x(), 0.0);
  rot.row(2) = Eigen::Vector3d::UnitZ();
  const Eigen::Vector2d o2 = wall.start + x0 * u;
  const Eigen::Vector3d origin(o2.x(), o2.y(), wall.bottom_z + o.bottom_m);
  int shape =
      o.mesh.empty()
          ? 0
          : Shape(w, {w->BodyShape("Tessellation", {w->FaceSet(o.mesh, rot, origin, e.cls)})});
  const bool door = e.cls == "door";
  // Panes split by vertical bars; a door's swing is not observed.
  static const char* const kPartitioning[] = {".SINGLE_PANEL.", ".DOUBLE_PANEL_VERTICAL.",
                                              ".TRIPLE_PANEL_VERTICAL."};
  const std::string operation = door                           ? ".NOTDEFINED."
                                : o.parts >= 1 && o.parts <= 3 ? kPartitioning[o.parts - 1]
                                                               : ".USERDEFINED.";
  const std::string user = !door && o.parts > 3 ? Str(std::to_string(o.parts) + " panes") : "$";
  int id = Product(w, e, e.id, w->Placement(pl, w->identity), shape,
                   Str(e.id) + "," + Real(o.height_m) + "," + Real(o.width_m) + "," +
                       Spec(e.cls).predefined + "," + operation + "," + user);
  w->f.Add("IFCRELFILLSELEMENT",
           w->Gid("fills:" + e.id) + ",$,$,$," + Ref(opening) + "," + Ref(id));
  const double width = Prop(e, "width"), height = Prop(e, "height");
  w->Quantities(id, e.id, Spec(e.cls).qto,
                {{"Width", 'L', width}, {"Height", 'L', height}, {"Area", 'A', width * height}});
  const Plane* host = FindPlane(model, o.host_plane);
  w->Properties(id, e.id, kEvidencePset,
                {TextProp("ElementId", "IFCIDENTIFIER", e.id),
                 IntProp("WorkingPoints", static_cast<long long>(o.inliers.size())),
                 TextProp("State", "IFCLABEL", o.state), IntProp("Parts", o.parts),
                 RealProp("BottomHeight", "IFCLENGTHMEASURE", o.bottom_m),
                 RealProp("HostPlaneRMS", "IFCLENGTHMEASURE", host ? host->rms_m : 0.0)});
}

void WriteSpace(Writer* w, const BuildingModel& model, const Element& e, const Room& room) {
  const double h = room.ceiling_z - room.floor_z;
  int pl = StoreyPlacement(w, e.storey, {0.0, 0.0, room.floor_z}, Eigen::Vector2d::UnitX());
  int shape = 0;
  if (room.footprint.size() >= 3 && h > 0) {
    int solid = w->Extrusion(PolygonProfile(w, room.footprint), w->identity, h, "room");
    shape = Shape(w, {w->BodyShape("SweptSolid", {solid})});
  }
  // Detected rooms carry generic names (room_NN): the long name numbers them from 1.
  const bool generic = room.name.empty() || room.name.rfind("room_", 0) == 0;
  const std::string long_name =
      generic ? "Room " + std::to_string(std::atoi(e.id.substr(5).c_str()) + 1) : room.name;
  int id = Product(w, e, e.id, pl, shape,
                   Str(long_name) + ",.ELEMENT.," + Spec("room").predefined + ",$");
  w->spaces[e.storey].push_back(id);
  w->Quantities(id, e.id, Spec("room").qto,
                {{"Height", 'L', Prop(e, "height")},
                 {"GrossFloorArea", 'A', Prop(e, "area")},
                 {"NetFloorArea", 'A', Prop(e, "area")},
                 {"GrossVolume", 'V', Prop(e, "volume")},
                 {"NetVolume", 'V', Prop(e, "volume")}});
  w->Properties(id, e.id, kEvidencePset,
                {TextProp("ElementId", "IFCIDENTIFIER", e.id),
                 IntProp("Doors", static_cast<long long>(room.doors.size()))});
}

namespace {

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       double* along) {
  const Eigen::Vector2d d = b - a;
  const double l2 = d.squaredNorm();
  *along = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (a + *along * d - p).norm();
}

// How wall x meets wall y: x's end (ATSTART / ATEND) within `tol` of y's
// axis, and where on y (its start, its end or along its path). False if apart.
bool EndMeets(const Wall& x, const Wall& y, double tol, const char** at_x, const char** at_y) {
  for (int end = 0; end < 2; ++end) {
    double s;
    if (SegmentDistance(end ? x.end : x.start, y.start, y.end, &s) > tol) continue;
    const double ly = y.length();
    *at_x = end ? ".ATEND." : ".ATSTART.";
    *at_y = s * ly <= tol ? ".ATSTART." : (1 - s) * ly <= tol ? ".ATEND." : ".ATPATH.";
    return true;
  }
  return false;
}

}  // namespace

void WriteWallJoins(Writer* w, const BuildingModel& model, const std::vector<Element>& elements) {
  const auto& walls = model.walls;
  for (size_t a = 0; a < walls.size(); ++a)
    for (size_t b = a + 1; b < walls.size(); ++b) {
      const Wall &wa = walls[a], &wb = walls[b];
      // Walls of different storeys do not join.
      if (std::abs(wa.bottom_z - wb.bottom_z) > 0.5 * (wa.top_z - wa.bottom_z)) continue;
      const double tol = 0.5 * (wa.thickness_m + wb.thickness_m) + kJoinSlackM;
      const char *at_a = nullptr, *at_b = nullptr;
      if (!EndMeets(wa, wb, tol, &at_a, &at_b) && !EndMeets(wb, wa, tol, &at_b, &at_a)) continue;
      const std::string key = elements[a].id + "|" + elements[b].id;
      w->f.Add("IFCRELCONNECTSPATHELEMENTS",
               w->Gid("join:" + key) + ",$,$,$,$," + Ref(w->product.at(elements[a].id)) + "," +
                   Ref(w->product.at(elements[b].id)) + ",(),()," + at_b + "," + at_a);
    }
}

}  // namespace scan2bim::formats::internal::ifc
