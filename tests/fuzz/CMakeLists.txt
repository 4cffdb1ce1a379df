# libFuzzer harnesses (clang only; scripts/fuzz.sh configures build-fuzz/ with
# -DSCAN2BIM_FUZZ=ON and builds just these targets).
find_package(liblzf CONFIG REQUIRED)  # the seeds compress with lzf_compress
find_package(TIFF REQUIRED)
foreach(format ply pcd xyz las e57 ptx tiff png pgm)
  add_executable(fuzz_${format} fuzz_reader.cc)
  target_compile_definitions(fuzz_${format} PRIVATE SCAN2BIM_FUZZ_FORMAT="${format}")
  target_include_directories(fuzz_${format} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(fuzz_${format} PRIVATE scan2bim_formats)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
endforeach()
# Config files (JSON, YAML): the parsers (config.cc, convert_options.cc) are
# built here with coverage; the stage options' Check() come from the normal
# build's uninstrumented libscan2bim_stages.a (SCAN2BIM_FUZZ_STAGES_LIB), which
# saves a second, sanitized build of the CGAL units.
set(SCAN2BIM_FUZZ_STAGES_LIB "${PROJECT_SOURCE_DIR}/build/src/stages/libscan2bim_stages.a"
    CACHE FILEPATH "libscan2bim_stages.a of a normal build, for the config fuzzers")
find_package(yaml-cpp CONFIG REQUIRED)
foreach(format json yaml)
  add_executable(fuzz_config_${format} fuzz_config.cc ${PROJECT_SOURCE_DIR}/src/batch/config.cc
                 ${PROJECT_SOURCE_DIR}/src/pipeline/convert_options.cc)
  target_compile_definitions(fuzz_config_${format} PRIVATE SCAN2BIM_FUZZ_FORMAT="${format}"
                             SCAN2BIM_WITH_YAML=1)
  target_include_directories(fuzz_config_${format} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(fuzz_config_${format} PRIVATE ${SCAN2BIM_FUZZ_STAGES_LIB} scan2bim_formats
                        scan2bim_core yaml-cpp CGAL::CGAL Threads::Threads)
  target_link_options(fuzz_config_${format} PRIVATE -fsanitize=fuzzer)
endforeach()
# Scene JSON: the simulator library is light (one CGAL unit) and built here.
add_executable(fuzz_scene fuzz_config.cc)
target_compile_definitions(fuzz_scene PRIVATE SCAN2BIM_FUZZ_FORMAT="json" SCAN2BIM_FUZZ_SCENE)
target_include_directories(fuzz_scene PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(fuzz_scene PRIVATE scan2bim_sim)
target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer)
add_executable(fuzz_make_seeds make_seeds.cc)
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(fuzz_make_seeds PRIVATE scan2bim_formats TIFF::TIFF liblzf::liblzf)
add_executable(fuzz_make_config_seeds make_config_seeds.cc
               ${PROJECT_SOURCE_DIR}/src/pipeline/convert_options.cc)
target_link_libraries(fuzz_make_config_seeds PRIVATE ${SCAN2BIM_FUZZ_STAGES_LIB} scan2bim_sim
                      scan2bim_formats scan2bim_core CGAL::CGAL Threads::Threads)
