steplab_add_test(NAME test_dcm_reference SOURCES dcm_reference_test.cc DEPS steplab::dcm)
steplab_add_test(NAME test_dcm_step_adapter SOURCES step_adapter_test.cc
                 DEPS steplab::dcm steplab::solvers)
