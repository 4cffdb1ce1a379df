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
scan2bim_add_test(formats_degenerate_test degenerate_input_test.cc LIBS scan2bim_formats)
