# Cross-cutting robustness checks (issue 10; docs/robustness.md): bad inputs
# at every boundary, replayed fuzzer findings, the steplab binary's exit
# status and output discipline, determinism.
steplab_add_test(NAME test_robustness_bad_inputs
  SOURCES bad_inputs_test.cc
  DEPS steplab::scenario steplab::qp steplab::mat_io steplab::model)
steplab_add_test(NAME test_robustness_model_api
  SOURCES model_api_test.cc
  DEPS steplab::model)

# Tests of the built `steplab` binary (run as a child process).
if(TARGET steplab)
  steplab_add_test(NAME test_robustness_cli_bad_input
    SOURCES cli_bad_input_test.cc
    DEPS)
  add_dependencies(test_robustness_cli_bad_input steplab)
  # Output directories as result sets: late bad input, interrupted and
  # concurrent runs, reruns (issue 17; formulations/cli/result_set.h).
  steplab_add_test(NAME test_robustness_cli_results
    SOURCES cli_results_test.cc
    DEPS)
  add_dependencies(test_robustness_cli_results steplab)
endif()
if(TARGET steplab)
  # Eight to sixteen closed-loop runs: labelled slow (skipped under the sanitizers).
  steplab_add_test(NAME test_robustness_determinism
    SOURCES determinism_test.cc
    DEPS nlohmann_json::nlohmann_json
    LABELS slow)
  add_dependencies(test_robustness_determinism steplab)
endif()
if(TARGET steplab::qp AND TARGET steplab::solvers)
  steplab_add_test(NAME test_robustness_qp_solvers
    SOURCES qp_solvers_test.cc
    DEPS steplab::qp steplab::solvers steplab::model)
endif()
if(TARGET steplab AND TARGET steplab::qp)
  steplab_add_test(NAME test_robustness_cli_solve_qp
    SOURCES cli_solve_qp_test.cc
    DEPS steplab::qp steplab::mat_io ${MATIO_LIBRARY})
  target_include_directories(test_robustness_cli_solve_qp PRIVATE ${MATIO_INCLUDE_DIR})
  add_dependencies(test_robustness_cli_solve_qp steplab)
endif()
