# Tests of the registration module (sweeps, ICP, depth images, CLI).
scan2bim_add_test(registration_sweep_test sweep_test.cc LIBS scan2bim_registration scan2bim_sim)
scan2bim_add_test(registration_icp_test icp_test.cc LIBS scan2bim_registration scan2bim_sim)
target_include_directories(registration_icp_test PRIVATE ${PROJECT_SOURCE_DIR}/src/registration)
scan2bim_add_test(registration_depth_test depth_test.cc LIBS scan2bim_registration)
scan2bim_add_test(registration_cli_test cli_test.cc LIBS scan2bim_registration scan2bim_sim)
add_dependencies(registration_cli_test scan2bim)
