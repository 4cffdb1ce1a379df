# Tests of the core module.
scan2bim_add_test(core_math_test math_test.cc LIBS scan2bim_core)
scan2bim_add_test(core_options_test options_test.cc LIBS scan2bim_core)
