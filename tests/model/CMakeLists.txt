steplab_add_test(NAME test_model_problem SOURCES problem_test.cc DEPS steplab::model)
steplab_add_test(NAME test_model_nlp_view SOURCES nlp_view_test.cc DEPS steplab::model)
steplab_add_test(NAME test_model_derivative_checker SOURCES derivative_checker_test.cc
  DEPS steplab::model)
target_include_directories(test_model_derivative_checker PRIVATE
  ${PROJECT_SOURCE_DIR}/examples/hs071)
steplab_add_test(NAME test_model_solver_options SOURCES solver_options_test.cc
  DEPS steplab::model)
# Its own executable: it replaces the global operator new to count allocations.
steplab_add_test(NAME test_model_allocations SOURCES allocation_test.cc DEPS steplab::model)
target_include_directories(test_model_allocations PRIVATE ${PROJECT_SOURCE_DIR}/examples/hs071)
steplab_add_test(NAME test_model_value_refresh SOURCES value_refresh_test.cc
  DEPS steplab::model)
