# scan2bim batch: inputs, resumable results, worker processes, summary.
add_library(scan2bim_batch STATIC
  config.cc
  index.cc
  inputs.cc
  results.cc
  progress.cc
  runner.cc
  summary.cc
)
target_link_libraries(scan2bim_batch PUBLIC scan2bim_pipeline scan2bim_core)

# YAML config files are optional: JSON always works.
find_package(yaml-cpp CONFIG QUIET)
if(TARGET yaml-cpp)
  target_link_libraries(scan2bim_batch PRIVATE yaml-cpp)
  target_compile_definitions(scan2bim_batch PRIVATE SCAN2BIM_WITH_YAML=1)
else()
  message(STATUS "yaml-cpp not found: batch --config accepts JSON only")
endif()
