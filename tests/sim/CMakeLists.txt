# Tests of the sim module.
scan2bim_add_test(sim_scene_test scene_test.cc LIBS scan2bim_sim)
scan2bim_add_test(sim_simulate_test simulate_test.cc LIBS scan2bim_sim)
scan2bim_add_test(sim_samples_test samples_test.cc LIBS scan2bim_sim)
scan2bim_add_test(sim_raycast_test raycast_test.cc LIBS scan2bim_sim)
target_include_directories(sim_raycast_test PRIVATE ${PROJECT_SOURCE_DIR}/src/sim)
scan2bim_add_test(sim_cli_test cli_test.cc LIBS scan2bim_sim scan2bim_formats)
add_dependencies(sim_cli_test scan2bim)
scan2bim_add_test(sim_ifc_scene_test ifc_scene_test.cc LIBS scan2bim_sim)
