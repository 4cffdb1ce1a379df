// IFC4 writer: geometric helpers, the spatial structure, and WriteIfc.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "internal/ifc_model.h"
#include "scan2bim/core/atomic_file.h"
#include "scan2bim/formats/write_ifc.h"

namespace scan2bim::formats::internal::ifc {

int Writer::Point(const Eigen::Vector3d& p) {
  return f.Add("IFCCARTESIANPOINT", RealList({p.x(), p.y(), p.z()}));
}
int Writer::Point2(const Eigen::Vector2d& p) {
  return f.Add("IFCCARTESIANPOINT", RealList({p.x(), p.y()}));
}
int Writer::Dir(const Eigen::Vector3d& d) {
  return f.Add("IFCDIRECTION", RealList({d.x(), d.y(), d.z()}));
}

int Writer::Axes(const Eigen::Vector3d& o, const Eigen::Vector3d& z, const Eigen::Vector3d& x) {
  const bool default_axes =
      z.isApprox(Eigen::Vector3d::UnitZ()) && x.isApprox(Eigen::Vector3d::UnitX());
  int p = o.isZero() && origin ? origin : Point(o);
  if (default_axes) return f.Add("IFCAXIS2PLACEMENT3D", Ref(p) + ",$,$");
  auto dir = [&](const Eigen::Vector3d& d) {
    return d == Eigen::Vector3d::UnitZ() && dir_z   ? dir_z
           : d == Eigen::Vector3d::UnitX() && dir_x ? dir_x
                                                    : Dir(d);
  };
  return f.Add("IFCAXIS2PLACEMENT3D", Ref(p) + "," + Ref(dir(z)) + "," + Ref(dir(x)));
}

int Writer::Placement(int rel_to, int axes) {
  return f.Add("IFCLOCALPLACEMENT", (rel_to ? Ref(rel_to) : "$") + "," + Ref(axes));
}

int Writer::ClosedPolyline(const std::vector<Eigen::Vector2d>& poly) {
  std::vector<int> pts;
  for (const auto& p : poly) pts.push_back(Point2(p));
  pts.push_back(pts.front());
  return f.Add("IFCPOLYLINE", RefList(pts));
}

int Writer::Extrusion(int profile, int position, double depth, const std::string& cls) {
  int solid = f.Add("IFCEXTRUDEDAREASOLID",
                    Ref(profile) + "," + Ref(position) + "," + Ref(dir_z) + "," + Real(depth));
  Style(solid, cls);
  return solid;
}

int Writer::BodyShape(const std::string& type, const std::vector<int>& items) {
  return f.Add("IFCSHAPEREPRESENTATION",
               Ref(body_ctx) + ",'Body'," + Str(type) + "," + RefList(items));
}

int Writer::FaceSet(const TriMesh& mesh, const Eigen::Matrix3d& rot, const Eigen::Vector3d& o,
                    const std::string& cls) {
  std::vector<std::string> pts, tris;
  for (const auto& v : mesh.vertices) {
    Eigen::Vector3d p = rot * (v - o);
    pts.push_back(RealList({p.x(), p.y(), p.z()}));
  }
  for (const auto& t : mesh.triangles)
    tris.push_back("(" + std::to_string(t.x() + 1) + "," + std::to_string(t.y() + 1) + "," +
                   std::to_string(t.z() + 1) + ")");
  int list = f.Add("IFCCARTESIANPOINTLIST3D", List(pts));
  int set = f.Add("IFCTRIANGULATEDFACESET", Ref(list) + ",$,$," + List(tris) + ",$");
  Style(set, cls);
  return set;
}

void Writer::Style(int item, const std::string& cls) {
  auto it = styles.find(cls);
  if (it != styles.end()) f.Add("IFCSTYLEDITEM", Ref(item) + ",(" + Ref(it->second) + "),$");
}

void Writer::Quantities(int product, const std::string& key, const std::string& qto,
                        const std::vector<Quantity>& q) {
  static const std::map<char, const char*> kEntity = {
      {'L', "IFCQUANTITYLENGTH"}, {'A', "IFCQUANTITYAREA"}, {'V', "IFCQUANTITYVOLUME"}};
  std::vector<int> ids;
  for (const Quantity& x : q)
    ids.push_back(f.Add(kEntity.at(x.kind), Str(x.name) + ",$,$," + Real(x.value) + ",$"));
  int set =
      f.Add("IFCELEMENTQUANTITY", Gid("qto:" + key) + ",$," + Str(qto) + ",$,$," + RefList(ids));
  f.Add("IFCRELDEFINESBYPROPERTIES",
        Gid("rel-qto:" + key) + ",$,$,$,(" + Ref(product) + ")," + Ref(set));
}

void Writer::Properties(int product, const std::string& key, const std::string& pset,
                        const std::vector<Property>& p) {
  std::vector<int> ids;
  for (const Property& x : p)
    ids.push_back(
        f.Add("IFCPROPERTYSINGLEVALUE", Str(x.name) + ",$," + x.type + "(" + x.value + "),$"));
  int set = f.Add("IFCPROPERTYSET", Gid("pset:" + key) + ",$," + Str(pset) + ",$," + RefList(ids));
  f.Add("IFCRELDEFINESBYPROPERTIES",
        Gid("rel-pset:" + key) + ",$,$,$,(" + Ref(product) + ")," + Ref(set));
}

Property IntProp(const char* name, long long v) { return {name, "IFCINTEGER", std::to_string(v)}; }
Property RealProp(const char* name, const char* type, double v) { return {name, type, Real(v)}; }
Property TextProp(const char* name, const char* type, const std::string& v) {
  return {name, type, Str(v)};
}
Property BoolProp(const char* name, bool v) { return {name, "IFCBOOLEAN", v ? ".T." : ".F."}; }

namespace {

// Storey elevations: the lowest room floor of each storey, else its lowest
// wall base or floor slab.
std::vector<double> StoreyElevations(const std::vector<Element>& elements) {
  int n = 1;
  for (const Element& e : elements) n = std::max(n, e.storey + 1);
  const double none = std::numeric_limits<double>::infinity();
  std::vector<double> room(n, none), other(n, none);
  for (const Element& e : elements) {
    if (e.cls == "room") room[e.storey] = std::min(room[e.storey], e.props.value("floor_z", 0.0));
    if (e.cls == "wall")
      other[e.storey] = std::min(other[e.storey], e.props.value("bottom_z", 0.0));
    if (e.cls == "floor") other[e.storey] = std::min(other[e.storey], e.props.value("z", 0.0));
  }
  std::vector<double> z(n);
  for (int s = 0; s < n; ++s) z[s] = room[s] < none ? room[s] : other[s] < none ? other[s] : 0.0;
  return z;
}

void WriteStyles(Writer* w, const std::vector<Element>& elements) {
  for (const Element& e : elements) {
    if (w->styles.count(e.cls)) continue;
    double rgb[3];
    ClassColor(e.cls, rgb);
    // Windows and rooms see-through, as in the OBJ and glTF materials.
    const double transparency = e.cls == "window" || e.cls == "room" ? 0.7 : 0.0;
    int colour =
        w->f.Add("IFCCOLOURRGB", "$," + Real(rgb[0]) + "," + Real(rgb[1]) + "," + Real(rgb[2]));
    int shading = w->f.Add("IFCSURFACESTYLESHADING", Ref(colour) + "," + Real(transparency));
    w->styles[e.cls] = w->f.Add("IFCSURFACESTYLE", Str(e.cls) + ",.BOTH.,(" + Ref(shading) + ")");
  }
}

int WriteUnitsAndContexts(Writer* w, const std::string& name) {
  StepFile& f = w->f;
  std::vector<int> units = {f.Add("IFCSIUNIT", "*,.LENGTHUNIT.,$,.METRE."),
                            f.Add("IFCSIUNIT", "*,.AREAUNIT.,$,.SQUARE_METRE."),
                            f.Add("IFCSIUNIT", "*,.VOLUMEUNIT.,$,.CUBIC_METRE."),
                            f.Add("IFCSIUNIT", "*,.PLANEANGLEUNIT.,$,.RADIAN.")};
  int assignment = f.Add("IFCUNITASSIGNMENT", RefList(units));
  // True north: the working frame's +y (scans carry no geodetic orientation).
  int north = f.Add("IFCDIRECTION", RealList({0.0, 1.0}));
  int ctx = f.Add("IFCGEOMETRICREPRESENTATIONCONTEXT",
                  "$,'Model',3,1.E-05," + Ref(w->identity) + "," + Ref(north));
  w->body_ctx = f.Add("IFCGEOMETRICREPRESENTATIONSUBCONTEXT",
                      "'Body','Model',*,*,*,*," + Ref(ctx) + ",$,.MODEL_VIEW.,$");
  w->axis_ctx = f.Add("IFCGEOMETRICREPRESENTATIONSUBCONTEXT",
                      "'Axis','Model',*,*,*,*," + Ref(ctx) + ",$,.GRAPH_VIEW.,$");
  return f.Add("IFCPROJECT", w->Gid("project") + ",$," + Str(name.empty() ? "scan2bim" : name) +
                                 ",$,$,$,$,(" + Ref(ctx) + ")," + Ref(assignment));
}

void Aggregate(Writer* w, const std::string& key, int whole, const std::vector<int>& parts) {
  w->f.Add("IFCRELAGGREGATES",
           w->Gid("agg:" + key) + ",$,$,$," + Ref(whole) + "," + RefList(parts));
}

}  // namespace

void WriteSpatialStructure(Writer* w, const BuildingModel& model,
                           const std::vector<Element>& elements, const std::string& name) {
  StepFile& f = w->f;
  w->origin = w->Point(Eigen::Vector3d::Zero());
  w->dir_z = w->Dir(Eigen::Vector3d::UnitZ());
  w->dir_x = w->Dir(Eigen::Vector3d::UnitX());
  w->identity = w->Axes(Eigen::Vector3d::Zero());
  WriteStyles(w, elements);
  int project = WriteUnitsAndContexts(w, name);
  // The site maps working coordinates to the input's axes and position (as
  // model.obj plus its model_origin_m: georeferenced scans keep their
  // coordinates) when the input is z-up; otherwise it stays in the working
  // frame (IFC is z-up).
  const Eigen::Matrix3d to_input = model.frame.rotation.transpose();
  int site_axes = model.frame.up_axis == "z"
                      ? w->Axes(model.frame.ModelOriginM(), to_input.col(2), to_input.col(0))
                      : w->identity;
  int site_pl = w->Placement(0, site_axes);
  int site = f.Add("IFCSITE",
                   w->Gid("site") + ",$,'Site',$,$," + Ref(site_pl) + ",$,$,.ELEMENT.,$,$,$,$,$");
  int building_pl = w->Placement(site_pl, w->identity);
  int building = f.Add("IFCBUILDING", w->Gid("building") + ",$,'Building',$,$," + Ref(building_pl) +
                                          ",$,$,.ELEMENT.,$,$,$");
  w->storey_z = StoreyElevations(elements);
  for (size_t s = 0; s < w->storey_z.size(); ++s) {
    const double z = w->storey_z[s];
    int pl = w->Placement(building_pl, w->Axes({0.0, 0.0, z}));
    const std::string label = "Storey " + std::to_string(s);
    w->storeys.push_back(f.Add("IFCBUILDINGSTOREY", w->Gid("storey:" + std::to_string(s)) + ",$," +
                                                        Str(label) + ",$,$," + Ref(pl) +
                                                        ",$,$,.ELEMENT.," + Real(z)));
    w->storey_placements.push_back(pl);
  }
  Aggregate(w, "project", project, {site});
  Aggregate(w, "site", site, {building});
  Aggregate(w, "building", building, w->storeys);
}

void WriteSpatialRelations(Writer* w) {
  for (size_t s = 0; s < w->storeys.size(); ++s) {
    const std::string key = std::to_string(s);
    auto sp = w->spaces.find(static_cast<int>(s));
    if (sp != w->spaces.end()) Aggregate(w, "storey:" + key, w->storeys[s], sp->second);
    auto c = w->contained.find(static_cast<int>(s));
    if (c != w->contained.end())
      w->f.Add(
          "IFCRELCONTAINEDINSPATIALSTRUCTURE",
          w->Gid("contain:" + key) + ",$,$,$," + RefList(c->second) + "," + Ref(w->storeys[s]));
  }
}

}  // namespace scan2bim::formats::internal::ifc

namespace scan2bim {

namespace ifc = formats::internal::ifc;

void WriteIfc(const std::string& path, const BuildingModel& model,
              const std::vector<Element>& elements, const IfcExportInfo& info) {
  ifc::Writer w;
  w.seed = info.checksum.empty() ? info.project_name : info.checksum;
  ifc::WriteSpatialStructure(&w, model, elements, info.project_name);
  // Elements come in the model's order (ListElements): walls, slabs, hosted
  // openings, rooms; each is paired with its model object by position.
  size_t opening = 0;
  w.opening_ids.resize(model.openings.size());
  for (const Element& e : elements) {
    if (e.cls == "wall") {
      w.wall_ids.push_back(e.id);
      ifc::WriteWall(&w, model, e, model.walls.at(w.wall_ids.size() - 1));
    } else if (e.cls == "floor" || e.cls == "ceiling") {
      w.slab_ids.push_back(e.id);
      ifc::WriteSlab(&w, model, e, model.slabs.at(w.slab_ids.size() - 1));
    } else if (e.cls == "door" || e.cls == "window") {
      while (model.openings.at(opening).host_wall < 0) ++opening;
      w.opening_ids[opening] = e.id;
      ifc::WriteOpening(&w, model, e, model.openings.at(opening++));
    } else if (e.cls == "room") {
      w.room_ids.push_back(e.id);
      ifc::WriteSpace(&w, model, e, model.rooms.at(w.room_ids.size() - 1));
    }
  }
  ifc::WriteWallJoins(&w, model, elements);
  ifc::WriteSpaceBoundaries(&w, model);
  ifc::WriteSpatialRelations(&w);
  WriteFileAtomically(path, "write", [&](std::ostream& os) {
    w.f.Write(os, std::filesystem::path(path).filename().string(),
              "scan2bim building model from " + info.project_name);
  });
}

}  // namespace scan2bim
