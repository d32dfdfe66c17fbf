set(ISMPC_TEST_DEPS steplab::ismpc steplab::footsteps steplab::sim steplab::solvers)
add_executable(ismpc_explore explore_main.cc)
target_link_libraries(ismpc_explore PRIVATE ${ISMPC_TEST_DEPS})
target_compile_definitions(ismpc_explore PRIVATE STEPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
steplab_add_test(NAME test_ismpc_qp SOURCES qp_assembly_test.cc DEPS steplab::ismpc steplab::solvers)
steplab_add_test(NAME test_ismpc_tails SOURCES tails_test.cc
  DEPS steplab::ismpc steplab::footsteps steplab::lip)
steplab_add_test(NAME test_ismpc_feasibility SOURCES feasibility_test.cc
  DEPS steplab::ismpc steplab::footsteps steplab::solvers)
steplab_add_test(NAME test_ismpc_closed_loop SOURCES closed_loop_test.cc
  DEPS ${ISMPC_TEST_DEPS} LABELS slow)
