// IFC writer: STEP string / real encoding, GlobalIds, and the entities of a
// small hand-made model (one room, four walls, a door, a window, two slabs).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "internal/ifc_step.h"
#include "scan2bim/formats/write_ifc.h"
#include "scan2bim/pipeline/elements.h"
#include "test_util.h"

namespace scan2bim {
namespace {

namespace ifc = formats::internal::ifc;
using ifc::Str;

TEST(formats_ifc_step, StringsAreEscapedPerIso10303_21) {
  EXPECT_EQ(Str("wall_000"), "'wall_000'");
  EXPECT_EQ(Str("O'Brien"), "'O''Brien'");
  EXPECT_EQ(Str("a\\b"), "'a\\\\b'");
  EXPECT_EQ(Str("K\xC3\xBC"
                "che"),
            "'K\\X2\\00FC\\X0\\che'");                           // Küche
  EXPECT_EQ(Str("\xC3\xA4\xC3\xB6"), "'\\X2\\00E400F6\\X0\\'");  // one group for a run
  EXPECT_EQ(Str("\xE2\x82\xAC"), "'\\X2\\20AC\\X0\\'");          // euro sign
  EXPECT_EQ(Str("\xF0\x9F\x8F\xA0"), "'\\X4\\0001F3E0\\X0\\'");  // beyond the BMP
  EXPECT_EQ(Str("a\nb"), "'a\\X2\\000A\\X0\\b'");                // control characters
  EXPECT_EQ(Str("\xFF"), "'\\X2\\FFFD\\X0\\'");                  // invalid UTF-8
}

TEST(formats_ifc_step, RealsAlwaysHaveADecimalPoint) {
  EXPECT_EQ(ifc::Real(1.0), "1.");
  EXPECT_EQ(ifc::Real(-2.5), "-2.5");
  EXPECT_EQ(ifc::Real(1e-5), "1.E-05");
  EXPECT_EQ(ifc::Real(-1e-12), "0.");
  EXPECT_EQ(ifc::Real(123456.75), "123456.75");
}

TEST(formats_ifc_step, GlobalIdsAre22IfcBase64CharactersAndDeterministic) {
  EXPECT_EQ(ifc::EncodeGlobalId(0, 0), "0000000000000000000000");
  EXPECT_EQ(ifc::EncodeGlobalId(~0ULL, ~0ULL), "3$$$$$$$$$$$$$$$$$$$$$");
  EXPECT_EQ(ifc::EncodeGlobalId(0, 64), "0000000000000000000010");
  const std::regex ok("[0-3][0-9A-Za-z_$]{21}");
  std::set<std::string> seen;
  for (const char* key : {"wall_000", "wall_001", "door_000", "project", "site"}) {
    std::string g = ifc::GlobalId("fnv1a64:0123456789abcdef", key);
    EXPECT_TRUE(std::regex_match(g, ok)) << g;
    EXPECT_EQ(g, ifc::GlobalId("fnv1a64:0123456789abcdef", key));
    EXPECT_NE(g, ifc::GlobalId("fnv1a64:0123456789abcdee", key));
    seen.insert(g);
  }
  EXPECT_EQ(seen.size(), 5u);
}

// A 4 m x 3 m room, 2.5 m high: walls along its edges (axes on the edges),
// a door in the first wall, a window in the second, floor and ceiling.
BuildingModel BoxModel() {
  BuildingModel m;
  const std::vector<Eigen::Vector2d> poly = {{0, 0}, {4, 0}, {4, 3}, {0, 3}};
  for (size_t i = 0; i < poly.size(); ++i) {
    Wall w;
    w.start = poly[i];
    w.end = poly[(i + 1) % poly.size()];
    w.top_z = 2.5;
    w.thickness_m = 0.2;
    w.face_length_m = w.length();
    w.rooms = {0};
    w.mesh = PrismMesh({w.start, w.end, w.end + Eigen::Vector2d(0.01, 0.01)}, 0, 2.5);
    m.walls.push_back(w);
  }
  Opening door;
  door.host_wall = 0;
  door.center = {1.0, 0.0, 1.0};
  door.width_m = 0.9;
  door.height_m = 2.0;
  door.state = "closed";
  door.mesh = BoxMesh({0.55, -0.02, 0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                      Eigen::Vector3d::UnitZ(), {0.9, 0.04, 2.0});
  Opening window = door;
  window.cls = PointClass::kWindow;
  window.host_wall = 1;
  window.center = {4.0, 1.5, 1.5};
  window.width_m = 1.2;
  window.height_m = 1.0;
  window.bottom_m = 1.0;
  window.parts = 2;
  Opening unhosted = door;  // not in the element list, not written
  unhosted.host_wall = -1;
  m.openings = {door, unhosted, window};
  Room r;
  r.name =
      "K\xC3\xBC"
      "che";
  r.footprint = poly;
  r.ceiling_z = 2.5;
  r.area_m2 = 12;
  r.volume_m3 = 30;
  r.doors = {0};
  r.mesh = PrismMesh(poly, 0, 2.5);
  m.rooms.push_back(r);
  for (PointClass c : {PointClass::kFloor, PointClass::kCeiling}) {
    Slab s;
    s.cls = c;
    s.room = 0;
    s.polygon = poly;
    s.z = c == PointClass::kFloor ? 0.0 : 2.5;
    s.thickness_m = 0.2;
    s.mesh = PrismMesh(poly, s.z - 0.2, s.z);
    m.slabs.push_back(s);
  }
  return m;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

size_t Count(const std::string& text, const std::string& entity) {
  size_t n = 0;
  for (size_t at = text.find("=" + entity + "("); at != std::string::npos;
       at = text.find("=" + entity + "(", at + 1))
    ++n;
  return n;
}

TEST(formats_ifc_writer, BoxModelHasTheSpatialTreeElementsAndRelations) {
  const std::string dir = testing::TempDir("ifc_writer");
  const BuildingModel m = BoxModel();
  const std::vector<Element> elements = ListElements(m);
  WriteIfc(dir + "/model.ifc", m, elements, {"fnv1a64:00000000000000ff", "box"});
  const std::string text = Slurp(dir + "/model.ifc");
  ASSERT_EQ(text.rfind("ISO-10303-21;\nHEADER;", 0), 0u);
  EXPECT_NE(text.find("FILE_SCHEMA(('IFC4'));"), std::string::npos);
  EXPECT_NE(text.find("END-ISO-10303-21;\n"), std::string::npos);
  const std::vector<std::pair<const char*, size_t>> expected = {
      {"IFCPROJECT", 1},
      {"IFCSITE", 1},
      {"IFCBUILDING", 1},
      {"IFCBUILDINGSTOREY", 1},
      {"IFCSPACE", 1},
      {"IFCWALL", 4},
      {"IFCWALLSTANDARDCASE", 0},
      {"IFCDOOR", 1},
      {"IFCWINDOW", 1},
      {"IFCOPENINGELEMENT", 2},
      {"IFCRELVOIDSELEMENT", 2},
      {"IFCRELFILLSELEMENT", 2},
      {"IFCSLAB", 1},
      {"IFCCOVERING", 1},
      {"IFCRELAGGREGATES", 4},  // project-site, site-building, building-storey, storey-space
      {"IFCRELCONTAINEDINSPATIALSTRUCTURE", 1},
      {"IFCMATERIALLAYERSETUSAGE", 4},
      {"IFCRELCONNECTSPATHELEMENTS", 4},  // the four corners
      {"IFCELEMENTQUANTITY", 9},
      {"IFCPROPERTYSET", 9},
      // First-level space boundaries: four walls, the door, the window, floor, ceiling.
      {"IFCRELSPACEBOUNDARY", 8},
      {"IFCCURVEBOUNDEDPLANE", 8},
      {"IFCGEOMETRICREPRESENTATIONSUBCONTEXT", 2},
      {"IFCPRESENTATIONSTYLEASSIGNMENT", 0}};
  for (const auto& [entity, n] : expected) EXPECT_EQ(Count(text, entity), n) << entity;
  // Quantities carry the element dimensions; the door its overall size.
  EXPECT_NE(text.find("IFCQUANTITYLENGTH('Width',$,$,0.9,$)"), std::string::npos);
  EXPECT_NE(text.find("IFCQUANTITYLENGTH('Length',$,$,4.,$)"), std::string::npos);
  EXPECT_NE(text.find(",2.,0.9,.DOOR.,.NOTDEFINED.,$);"), std::string::npos);
  EXPECT_NE(text.find(",1.,1.2,.WINDOW.,.DOUBLE_PANEL_VERTICAL.,$);"), std::string::npos);
  EXPECT_NE(text.find("IFCLABEL('closed')"), std::string::npos);
  EXPECT_NE(text.find("'K\\X2\\00FC\\X0\\che'"), std::string::npos);  // the room's LongName
  EXPECT_NE(text.find("'Axis','Curve2D'"), std::string::npos);
  // The faces of the two walls with an opening have it as a hole; the others none.
  const std::regex holed("IFCCURVEBOUNDEDPLANE\\(#\\d+,#\\d+,\\(#\\d+\\)\\);");
  EXPECT_EQ(
      std::distance(std::sregex_iterator(text.begin(), text.end(), holed), std::sregex_iterator()),
      2);
  // GlobalIds are unique.
  std::set<std::string> ids;
  const std::regex gid("\\(('[0-9A-Za-z_$]{22}'),\\$,");
  size_t products = 0;
  for (std::sregex_iterator it(text.begin(), text.end(), gid), end; it != end; ++it, ++products)
    ids.insert((*it)[1]);
  EXPECT_EQ(ids.size(), products);
  EXPECT_GT(products, 30u);
}

TEST(formats_ifc_writer, SameInputGivesTheSameBytesAnotherChecksumOtherIds) {
  const std::string dir = testing::TempDir("ifc_writer_det");
  const BuildingModel m = BoxModel();
  const std::vector<Element> elements = ListElements(m);
  for (const char* sub : {"/a", "/b", "/c"}) std::filesystem::create_directories(dir + sub);
  WriteIfc(dir + "/a/model.ifc", m, elements, {"fnv1a64:1", "box"});
  WriteIfc(dir + "/b/model.ifc", m, elements, {"fnv1a64:1", "box"});
  WriteIfc(dir + "/c/model.ifc", m, elements, {"fnv1a64:2", "box"});
  const std::string a = Slurp(dir + "/a/model.ifc"), b = Slurp(dir + "/b/model.ifc"),
                    c = Slurp(dir + "/c/model.ifc");
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
  EXPECT_EQ(a.size(), c.size());  // only the GlobalIds differ
}

// Two rooms side by side (4 m and 3 m by 3 m, 2.5 m high) in a ring of
// 0.1 m walls with one wall between them; footprints at the wall faces.
BuildingModel TwoRoomModel() {
  BuildingModel m;
  auto wall = [&](Eigen::Vector2d a, Eigen::Vector2d b) {
    Wall w;
    w.start = a;
    w.end = b;
    w.top_z = 2.5;
    w.thickness_m = 0.1;
    w.normal = Eigen::Vector2d(-(b - a).y(), (b - a).x()).normalized();
    m.walls.push_back(w);
  };
  wall({0, 0}, {7, 0});
  wall({7, 0}, {7, 3});
  wall({7, 3}, {0, 3});
  wall({0, 3}, {0, 0});
  wall({4, 0}, {4, 3});
  for (const auto& [x0, x1] : {std::pair{0.05, 3.95}, std::pair{4.05, 6.95}}) {
    Room r;
    r.footprint = {{x0, 0.05}, {x1, 0.05}, {x1, 2.95}, {x0, 2.95}};
    // The first room's south edge in two at x = 2, where a door stands.
    if (x0 < 1) r.footprint.insert(r.footprint.begin() + 1, Eigen::Vector2d(2.0, 0.05));
    r.ceiling_z = 2.5;
    r.area_m2 = (x1 - x0) * 2.9;
    m.rooms.push_back(r);
  }
  Opening door;
  door.host_wall = 0;
  door.center = {2.0, 0.0, 1.0};
  door.width_m = 0.9;
  door.height_m = 2.0;
  m.openings.push_back(door);
  return m;
}

// Boundaries per room: its walls (the long ones clipped to the room; the
// south wall twice in the first room, along both halves of its split edge),
// the door once per half, the wall between the rooms internal from both
// sides, the others not known. GlobalIds stay unique.
TEST(formats_ifc_writer, SpaceBoundariesOfTwoRoomsShareTheirWall) {
  const std::string dir = testing::TempDir("ifc_writer_rooms");
  const BuildingModel m = TwoRoomModel();
  WriteIfc(dir + "/model.ifc", m, ListElements(m), {"fnv1a64:2", "rooms"});
  const std::string text = Slurp(dir + "/model.ifc");
  EXPECT_EQ(Count(text, "IFCRELSPACEBOUNDARY"), 11u);
  const std::regex internal("IFCRELSPACEBOUNDARY\\([^;]*,\\.PHYSICAL\\.,\\.INTERNAL\\.\\);");
  EXPECT_EQ(std::distance(std::sregex_iterator(text.begin(), text.end(), internal),
                          std::sregex_iterator()),
            2);
  // The second room's face on the long south wall: 2.9 m (not the wall's 7 m) by 2.5 m.
  EXPECT_NE(text.find("IFCCARTESIANPOINT((2.9,0.))"), std::string::npos);
  EXPECT_NE(text.find("IFCCARTESIANPOINT((2.9,2.5))"), std::string::npos);
  EXPECT_EQ(text.find("IFCCARTESIANPOINT((7.,2.5))"), std::string::npos);
  std::set<std::string> ids;
  size_t rooted = 0;
  const std::regex gid("=IFC\\w+\\(('[0-9A-Za-z_$]{22}'),");
  for (std::sregex_iterator it(text.begin(), text.end(), gid), end; it != end; ++it, ++rooted)
    ids.insert((*it)[1]);
  EXPECT_EQ(ids.size(), rooted);
}

}  // namespace
}  // namespace scan2bim
