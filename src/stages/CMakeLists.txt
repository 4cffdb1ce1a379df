# Stages: frame, preprocess, planes, classify, openings, rooms. CGAL stays in a
# few translation units (orient_mst.cc, region_growing.cc and the shape units).
add_library(scan2bim_stages STATIC
  build_model.cc
  build_walls.cc
  classify.cc
  classify_cut_tops.cc
  classify_enclosure.cc
  classify_floors.cc
  classify_walls.cc
  detect_frame.cc
  scan_pattern.cc
  frame_directions.cc
  detect_planes.cc
  mesh_check.cc
  point_ops.cc
  orient_mst.cc
  preprocess.cc
  surface_noise.cc
  two_faced_normals.cc
  plane_noise.cc
  up_evidence.cc
  region_growing.cc
  wall_mesh.cc
  wall_joins.cc
  wall_side.cc
  slab_outline.cc
  slab_raster.cc
  detect_openings.cc
  opening_raster.cc
  opening_raster_face.cc
  opening_candidates.cc
  opening_corners.cc
  opening_point_index.cc
  opening_fit.cc
  opening_merge.cc
  opening_rules.cc
  opening_trim.cc
  opening_shapes.cc
  opening_windows.cc
  segment_rooms.cc
  room_describe.cc
  sensor_origins.cc
  room_grid.cc
  room_cells.cc
  room_footprint.cc
  room_slab_zone.cc
  room_space.cc
  room_graph.cc
  room_doorways.cc
  viewpoints.cc
  voxel_occupancy.cc
)
target_include_directories(scan2bim_stages PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scan2bim_stages PUBLIC scan2bim_core PRIVATE CGAL::CGAL $<BUILD_INTERFACE:nanoflann::nanoflann> Threads::Threads)
