# Tests of the stages module.
foreach(t classify frame openings openings_walls planes preprocess rooms rooms_probe sensor_origins viewpoints)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}_test.cc)
    scan2bim_add_test(stages_${t}_test ${t}_test.cc LIBS scan2bim_stages scan2bim_sim scan2bim_formats)
  endif()
endforeach()
# The rooms stage's point labelling, on its private voxel grid.
target_include_directories(stages_rooms_probe_test PRIVATE ${PROJECT_SOURCE_DIR}/src/stages)
target_include_directories(stages_preprocess_test PRIVATE ${PROJECT_SOURCE_DIR}/src/stages)
