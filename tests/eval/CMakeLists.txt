# Tests of the eval module.
scan2bim_add_test(eval_evaluate_test evaluate_test.cc LIBS scan2bim_eval)
# End-to-end through the file loader (and the executable, when built).
scan2bim_add_test(eval_files_test files_test.cc LIBS scan2bim_eval)
scan2bim_add_test(eval_observed_test observed_test.cc LIBS scan2bim_eval)
