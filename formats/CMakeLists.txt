# Point-cloud readers (PLY, PCD, text, LAS, E57, PTX) and PLY writers.
find_package(liblzf CONFIG QUIET)
if(TARGET liblzf::liblzf)
  set(SCAN2BIM_LZF liblzf::liblzf)
else()
  find_path(LZF_INCLUDE_DIR lzf.h PATH_SUFFIXES liblzf REQUIRED)
  find_library(LZF_LIBRARY lzf REQUIRED)
  add_library(scan2bim_lzf INTERFACE)
  target_include_directories(scan2bim_lzf INTERFACE ${LZF_INCLUDE_DIR})
  target_link_libraries(scan2bim_lzf INTERFACE ${LZF_LIBRARY})
  set(SCAN2BIM_LZF scan2bim_lzf)
endif()

find_package(TinyGLTF REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)  # not CGAL's FindOpenMesh, which fails with Debian's

add_library(scan2bim_formats STATIC
  chunk_reader.cc
  columns.cc
  depth_image.cc
  e57_pages.cc
  e57_reader.cc
  e57_stream.cc
  e57_xml.cc
  input_file.cc
  kinect_source.cc
  gltf_writer.cc
  html_index.cc
  html_report.cc
  ifc_boundaries.cc
  ifc_elements.cc
  ifc_step.cc
  ifc_writer.cc
  las_reader.cc
  las_writer.cc
  mapped_file.cc
  obj_writer.cc
  openmesh_writer.cc
  pcd_reader.cc
  ptx_reader.cc
  ply_header.cc
  ply_reader.cc
  ply_binary.cc
  ply_writer.cc
  point_stream.cc
  read_cloud.cc
  svg_plan.cc
  svg_util.cc
  text_scan.cc
  xyz_reader.cc
)
target_link_libraries(scan2bim_formats PUBLIC scan2bim_core PRIVATE ${SCAN2BIM_LZF})
# The E57 XML section (libexpat1-dev).
find_package(EXPAT REQUIRED)
target_link_libraries(scan2bim_formats PRIVATE EXPAT::EXPAT)
# GCC 12 warns inside OpenMesh's own PropertyT<Vec3d>::push_back (a default
# VectorT is uninitialised by design); not our code.
set_source_files_properties(openmesh_writer.cc PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)

# Depth images (libpng, libtiff) and Kinect v1 capture (libfreenect, optional).
find_package(PNG REQUIRED)
find_package(TIFF REQUIRED)
target_link_libraries(scan2bim_formats PRIVATE PNG::PNG TIFF::TIFF)
if(NOT SCAN2BIM_WITH_FREENECT STREQUAL "OFF")
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(FREENECT IMPORTED_TARGET libfreenect)
  endif()
  if(FREENECT_FOUND)
    target_link_libraries(scan2bim_formats PRIVATE PkgConfig::FREENECT)
    target_compile_definitions(scan2bim_formats PRIVATE SCAN2BIM_WITH_FREENECT)
    message(STATUS "scan2bim: Kinect capture via libfreenect ${FREENECT_VERSION}")
  elseif(SCAN2BIM_WITH_FREENECT STREQUAL "ON")
    message(FATAL_ERROR "SCAN2BIM_WITH_FREENECT=ON but libfreenect was not found (libfreenect-dev)")
  else()
    message(STATUS "scan2bim: libfreenect not found, capture works from recordings only")
  endif()
endif()
# tinygltf stays private to formats/ (Debian ships it compiled: no TINYGLTF_IMPLEMENTATION).
target_link_libraries(scan2bim_formats PRIVATE TinyGLTF::TinyGLTF OpenMeshCore)
