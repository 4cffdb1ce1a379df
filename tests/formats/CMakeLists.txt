# Tests of the formats module.
find_package(liblzf CONFIG REQUIRED)  # the PCD tests compress with lzf_compress

scan2bim_add_test(formats_ply_test ply_reader_test.cc LIBS scan2bim_formats)
scan2bim_add_test(formats_pcd_test pcd_reader_test.cc LIBS scan2bim_formats liblzf::liblzf)
scan2bim_add_test(formats_text_test xyz_reader_test.cc LIBS scan2bim_formats)
scan2bim_add_test(formats_las_test las_reader_test.cc LIBS scan2bim_formats)
scan2bim_add_test(formats_bad_input_test bad_input_test.cc LIBS scan2bim_formats)
scan2bim_add_test(formats_ply_writer_test ply_writer_test.cc LIBS scan2bim_formats)
scan2bim_add_test(formats_real_data_test real_data_test.cc LIBS scan2bim_formats)
find_package(TinyGLTF REQUIRED)  # reads the written glTF back
find_package(OpenMesh CONFIG REQUIRED)  # ... and the OpenMesh model
scan2bim_add_test(formats_model_writer_test model_writer_test.cc
  LIBS scan2bim_formats TinyGLTF::TinyGLTF OpenMeshCore)
# OpenMesh's own header warning, as in formats/CMakeLists.txt.
set_source_files_properties(model_writer_test.cc PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
# The IFC writer; its STEP encoding header is internal to formats/. ListElements
# (pipeline) makes the element list the writer takes.
scan2bim_add_test(formats_ifc_writer_test ifc_writer_test.cc LIBS scan2bim_formats scan2bim_pipeline)
target_include_directories(formats_ifc_writer_test PRIVATE ${PROJECT_SOURCE_DIR}/formats)
# E57 / PTX: the simulated multi-station scans come from the simulator.
scan2bim_add_test(formats_e57_test e57_reader_test.cc LIBS scan2bim_formats scan2bim_sim)
scan2bim_add_test(formats_ptx_test ptx_reader_test.cc LIBS scan2bim_formats scan2bim_sim)
# Not a test: the E57 / PTX reading benchmark of scripts/bench_e57.sh.
add_executable(formats_scan_file_bench scan_file_bench.cc)
target_link_libraries(formats_scan_file_bench PRIVATE scan2bim_formats scan2bim_sim)
target_include_directories(formats_scan_file_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
scan2bim_add_test(formats_point_stream_test point_stream_test.cc LIBS scan2bim_formats)
scan2bim_add_test(formats_degenerate_test degenerate_input_test.cc LIBS scan2bim_formats)
scan2bim_add_test(formats_plan_writer_test plan_writer_test.cc LIBS scan2bim_formats)
