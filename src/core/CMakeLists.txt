add_library(scan2bim_core STATIC
  atomic_file.cc
  checksum.cc
  log.cc
  mesh.cc
  options.cc
  point_cloud.cc
)
# The generated scan2bim/version.h lives in the build tree's include/.
target_include_directories(scan2bim_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(scan2bim_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
