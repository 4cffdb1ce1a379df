add_library(scan2bim_pipeline STATIC
  convert.cc
  convert_options.cc
  elements.cc
  frame_mesh.cc
  merge.cc
  merge_parts.cc
  merge_read.cc
  refine_align.cc
  refine_axes.cc
  refine_jambs.cc
  refine_mlesac.cc
  refine_frame.cc
  refine_depth.cc
  refine_openings.cc
  refine_run.cc
  report.cc
  split.cc
  split_memory.cc
  split_stream.cc
  views.cc
)
target_link_libraries(scan2bim_pipeline PUBLIC scan2bim_registration scan2bim_stages scan2bim_formats scan2bim_core)
