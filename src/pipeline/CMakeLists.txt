add_library(scan2bim_pipeline STATIC
  convert.cc
  convert_options.cc
  elements.cc
  merge.cc
  merge_parts.cc
  merge_read.cc
  report.cc
  split.cc
  views.cc
)
target_link_libraries(scan2bim_pipeline PUBLIC scan2bim_stages scan2bim_formats scan2bim_core)
