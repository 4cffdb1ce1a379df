scan2bim_add_test(batch_inputs_test inputs_test.cc LIBS scan2bim_batch)
scan2bim_add_test(batch_run_test run_test.cc LIBS scan2bim_batch scan2bim_sim)
# The end-to-end tests run the real executable.
add_dependencies(batch_run_test scan2bim)
scan2bim_add_test(batch_index_test index_test.cc LIBS scan2bim_batch)
