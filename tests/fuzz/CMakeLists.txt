# libFuzzer harnesses (clang only; scripts/fuzz.sh configures build-fuzz/ with
# -DSCAN2BIM_FUZZ=ON and builds just these targets).
find_package(liblzf CONFIG REQUIRED)  # the seeds compress with lzf_compress
find_package(TIFF REQUIRED)
foreach(format ply pcd xyz las tiff png pgm)
  add_executable(fuzz_${format} fuzz_reader.cc)
  target_compile_definitions(fuzz_${format} PRIVATE SCAN2BIM_FUZZ_FORMAT="${format}")
  target_link_libraries(fuzz_${format} PRIVATE scan2bim_formats)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(fuzz_make_seeds make_seeds.cc)
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(fuzz_make_seeds PRIVATE scan2bim_formats TIFF::TIFF liblzf::liblzf)
