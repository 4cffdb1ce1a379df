add_executable(scan2bim
  main.cc
  cli_options.cc
  cmd_batch.cc
  cmd_capture.cc
  cmd_convert.cc
  cmd_evaluate.cc
  cmd_info.cc
  cmd_refine_openings.cc
  cmd_register.cc
  cmd_simulate.cc
  cmd_split.cc
  cmd_merge.cc
)
target_link_libraries(scan2bim PRIVATE
  scan2bim_batch scan2bim_registration scan2bim_pipeline scan2bim_sim scan2bim_eval scan2bim_formats scan2bim_core
  Boost::program_options)
