# The scene simulator: scene JSON, scene -> labelled triangles, ray casting
# (the only CGAL translation unit: raycast.cc), TLS / Kinect v1 sensors, truth;
# mesh scenes (IFC exports, mesh_*.cc).
add_library(scan2bim_sim STATIC
  polygon.cc
  scene.cc
  scene_json.cc
  scene_mesh.cc
  scene_mesh_openings.cc
  scene_openings.cc
  raycast.cc
  kinect_frames.cc
  sensors.cc
  truth.cc
  select.cc
  mesh_scene.cc
  mesh_prepare.cc
  mesh_rooms.cc
  mesh_walls.cc
  mesh_openings.cc
  mesh_model.cc
)
target_include_directories(scan2bim_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scan2bim_sim PUBLIC scan2bim_core PRIVATE CGAL::CGAL Threads::Threads)
