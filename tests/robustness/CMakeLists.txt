# Cross-cutting robustness checks (issue 10; docs/robustness.md): bad inputs
# at every boundary, replayed fuzzer findings, the steplab binary's exit
# status and output discipline, determinism.
steplab_add_test(NAME test_robustness_bad_inputs
  SOURCES bad_inputs_test.cc
  DEPS steplab::scenario steplab::qp steplab::model)
