steplab_add_test(NAME test_dcm_reference SOURCES dcm_reference_test.cc DEPS steplab::dcm)
steplab_add_test(NAME test_dcm_step_adapter SOURCES step_adapter_test.cc
                 DEPS steplab::dcm steplab::solvers)
steplab_add_test(NAME test_dcm_replanning_rule SOURCES replanning_rule_test.cc DEPS steplab::dcm)
steplab_add_test(NAME test_dcm_settings SOURCES dcm_settings_test.cc DEPS steplab::dcm)
steplab_add_test(NAME test_dcm_controller SOURCES dcm_controller_test.cc
                 DEPS steplab::dcm steplab::footsteps steplab::sim steplab::solvers)
# Counts allocations (tests/common/counting_malloc.h): its own executable.
steplab_add_test(NAME test_dcm_step_adapter_allocation SOURCES step_adapter_allocation_test.cc
                 DEPS steplab::dcm steplab::solvers)
steplab_wrap_malloc(test_dcm_step_adapter_allocation)
steplab_add_test(NAME test_dcm_min_step_width SOURCES min_step_width_test.cc
                 DEPS steplab::dcm steplab::footsteps steplab::sim steplab::solvers)
