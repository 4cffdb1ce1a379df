find_package(GTest REQUIRED)
include(GoogleTest)

# Per-test timeout: ASan + UBSan at -O1 (scripts/test_sanitize.sh) run the
# scene tests 2-5x slower than Release.
if(SCAN2BIM_SANITIZE)
  set(SCAN2BIM_TEST_TIMEOUT_S 1800)
else()
  set(SCAN2BIM_TEST_TIMEOUT_S 600)
endif()

# scan2bim_add_test(name source... LIBS lib...): one gtest binary per module test file.
function(scan2bim_add_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    SCAN2BIM_DATA_DIR="${SCAN2BIM_DATA_DIR}"
    SCAN2BIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SCAN2BIM_BINARY="$<TARGET_FILE:scan2bim>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${SCAN2BIM_TEST_TIMEOUT_S})
endfunction()

add_subdirectory(core)
add_subdirectory(formats)
add_subdirectory(sim)
add_subdirectory(stages)
add_subdirectory(eval)
add_subdirectory(registration)
add_subdirectory(pipeline)
add_subdirectory(batch)

# docs/stages/*.md option tables match the binary's option definitions.
add_test(NAME docs_option_tables
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/gen_option_docs.sh --check $<TARGET_FILE:scan2bim>)

# batch prints the same resolved convert options as convert (one flag, one printer).
add_test(NAME batch_print_options_same_as_convert
         COMMAND bash -c "set -e; for f in json markdown; do diff <(\"$0\" convert --print-options=$f) <(\"$0\" batch --print-options=$f); done; \"$0\" batch --print-options | grep -q voxel_size_m"
                 $<TARGET_FILE:scan2bim>)

# Tests that run the scan2bim binary itself (a module-limited sanitizer build
# that does not build it leaves them out by this label).
set_tests_properties(docs_option_tables batch_print_options_same_as_convert
                     PROPERTIES LABELS runs_binary)
