// Scene JSON: serialisation of a box scene (SceneToJson).
#include <string>

#include "scan2bim/core/error.h"
#include "scan2bim/sim/scene.h"

namespace scan2bim::sim {
namespace {

using nlohmann::json;

const char* DoorStateName(DoorState s) {
  switch (s) {
    case DoorState::kOpen:
      return "open";
    case DoorState::kClosed:
      return "closed";
    case DoorState::kAjar:
      return "ajar";
  }
  return "open";
}

}  // namespace

json SceneToJson(const Scene& s) {
  if (s.mesh)
    throw Error("simulate", "", "scene \"" + s.name + "\" is a mesh scene: not serialised");
  json j;
  j["name"] = s.name;
  j["wall_thickness_m"] = s.wall_thickness_m;
  j["rooms"] = json::array();
  for (const SceneRoom& r : s.rooms) {
    json poly = json::array();
    for (const auto& v : r.polygon) poly.push_back({v.x(), v.y()});
    j["rooms"].push_back(
        {{"name", r.name}, {"polygon", poly}, {"floor_z", r.floor_z}, {"ceiling_z", r.ceiling_z}});
  }
  j["doors"] = json::array();
  for (const SceneDoor& d : s.doors) {
    json o = {{"at", {d.at.x(), d.at.y()}}, {"width_m", d.width_m},
              {"height_m", d.height_m},     {"state", DoorStateName(d.state)},
              {"recess_m", d.recess_m},     {"ajar_angle_deg", d.ajar_angle_deg},
              {"bottom_m", d.bottom_m}};
    if (!d.room.empty()) o["room"] = d.room;
    if (d.lining_m > 0) o["lining_m"] = d.lining_m;
    j["doors"].push_back(o);
  }
  j["windows"] = json::array();
  for (const SceneWindow& w : s.windows) {
    json o = {{"at", {w.at.x(), w.at.y()}}, {"width_m", w.width_m}, {"height_m", w.height_m},
              {"sill_m", w.sill_m},         {"frame_m", w.frame_m}, {"mullions", w.mullions}};
    if (!w.room.empty()) o["room"] = w.room;
    if (w.frame_depth_m > 0) o["frame_depth_m"] = w.frame_depth_m;
    if (w.frame_offset_m >= 0) o["frame_offset_m"] = w.frame_offset_m;
    if (w.sill_depth_m > 0) {
      o["sill_depth_m"] = w.sill_depth_m;
      o["sill_thickness_m"] = w.sill_thickness_m;
    }
    j["windows"].push_back(o);
  }
  j["boxes"] = json::array();
  for (const SceneBox& b : s.boxes) {
    json o = {{"min", {b.min.x(), b.min.y(), b.min.z()}},
              {"max", {b.max.x(), b.max.y(), b.max.z()}},
              {"yaw_deg", b.yaw_deg}};
    if (!b.name.empty()) o["name"] = b.name;
    j["boxes"].push_back(o);
  }
  j["stations"] = json::array();
  for (const SceneStation& st : s.stations) {
    json o = {{"position", {st.position.x(), st.position.y(), st.position.z()}},
              {"yaw_deg", st.yaw_deg}};
    if (!st.kinect_pan_deg.empty()) o["kinect_pan_deg"] = st.kinect_pan_deg;
    if (!st.kinect_tilt_deg.empty()) o["kinect_tilt_deg"] = st.kinect_tilt_deg;
    j["stations"].push_back(o);
  }
  if (!s.simulate.empty()) j["simulate"] = s.simulate;
  return j;
}

}  // namespace scan2bim::sim
