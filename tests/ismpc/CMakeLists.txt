set(ISMPC_TEST_DEPS steplab::ismpc steplab::footsteps steplab::sim steplab::solvers)
steplab_add_test(NAME test_ismpc_qp SOURCES qp_assembly_test.cc DEPS steplab::ismpc steplab::solvers)
steplab_add_test(NAME test_ismpc_tails SOURCES tails_test.cc
  DEPS steplab::ismpc steplab::footsteps steplab::lip)
steplab_add_test(NAME test_ismpc_feasibility SOURCES feasibility_test.cc
  DEPS steplab::ismpc steplab::footsteps steplab::solvers)
steplab_add_test(NAME test_ismpc_closed_loop SOURCES closed_loop_test.cc
  DEPS ${ISMPC_TEST_DEPS} LABELS slow)
steplab_add_test(NAME test_ismpc_settings SOURCES settings_test.cc DEPS steplab::ismpc)
steplab_add_test(NAME test_ismpc_formulation_classes SOURCES formulation_classes_test.cc
  DEPS steplab::ismpc steplab::footsteps)
steplab_add_test(NAME test_ismpc_offset SOURCES offset_formulation_test.cc DEPS ${ISMPC_TEST_DEPS})
# Its own executable: it replaces the global operator new to count allocations.
steplab_add_test(NAME test_ismpc_offset_allocations SOURCES offset_allocation_test.cc
  DEPS ${ISMPC_TEST_DEPS})
steplab_add_test(NAME test_ismpc_incremental SOURCES incremental_update_test.cc
  DEPS steplab::ismpc steplab::footsteps)
steplab_add_test(NAME test_ismpc_step_reach SOURCES step_reach_test.cc
  DEPS steplab::ismpc steplab::footsteps steplab::solvers)
steplab_add_test(NAME test_ismpc_frame_invariance SOURCES frame_invariance_test.cc LABELS slow
  DEPS ${ISMPC_TEST_DEPS})
steplab_add_test(NAME test_ismpc_quantities SOURCES quantities_test.cc
  DEPS steplab::ismpc steplab::footsteps steplab::solvers steplab::lip)
# Counts allocations (tests/common/counting_malloc.h): its own executable.
steplab_add_test(NAME test_ismpc_quantities_allocation SOURCES quantities_allocation_test.cc
  DEPS steplab::ismpc steplab::footsteps)
steplab_wrap_malloc(test_ismpc_quantities_allocation)
# examples/ismpc_custom_constraint in each formulation: the bound holds in
# the closed-loop log and the walk recovers (--check; exit 1 otherwise). Slow
# under ASan (the sparse run); a bad flag exits 2.
if(TARGET ismpc_custom_constraint)
  foreach(formulation condensed sparse offset)
    add_test(NAME ismpc_custom_constraint_${formulation}
             COMMAND $<TARGET_FILE:ismpc_custom_constraint> --formulation ${formulation} --check)
    set_tests_properties(ismpc_custom_constraint_${formulation} PROPERTIES LABELS slow)
  endforeach()
  add_test(NAME ismpc_custom_constraint_bad_flag
           COMMAND $<TARGET_FILE:ismpc_custom_constraint> --formulation dense)
  set_tests_properties(ismpc_custom_constraint_bad_flag PROPERTIES WILL_FAIL TRUE)
endif()
steplab_add_test(NAME test_ismpc_zmp_margin SOURCES zmp_margin_test.cc DEPS ${ISMPC_TEST_DEPS}
  LABELS slow)
