# Tests of the eval module.
scan2bim_add_test(eval_evaluate_test evaluate_test.cc LIBS scan2bim_eval)
# End-to-end through the file loader (and the executable, when built).
scan2bim_add_test(eval_files_test files_test.cc LIBS scan2bim_eval)
scan2bim_add_test(eval_observed_test observed_test.cc LIBS scan2bim_eval)
# Observed openings on the simulator's own scans (Kinect range limit, TLS).
scan2bim_add_test(eval_observed_sim_test observed_sim_test.cc LIBS scan2bim_eval scan2bim_sim)
scan2bim_add_test(eval_ribbons_test ribbons_test.cc LIBS scan2bim_eval)
