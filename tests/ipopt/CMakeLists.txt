steplab_add_test(NAME test_ipopt_solver SOURCES ipopt_solver_test.cc
  DEPS steplab::ipopt steplab::model)
target_include_directories(test_ipopt_solver PRIVATE ${PROJECT_SOURCE_DIR}/examples/hs071)
steplab_add_test(NAME test_ipopt_options SOURCES ipopt_options_test.cc
  DEPS steplab::ipopt steplab::model)
target_include_directories(test_ipopt_options PRIVATE ${PROJECT_SOURCE_DIR}/examples/hs071)
steplab_add_test(NAME test_ipopt_registry SOURCES registry_test.cc
  DEPS steplab::solvers steplab::model)
# NaN / Inf data through every back-end of the registry (Ipopt and the qp solvers).
steplab_add_test(NAME test_ipopt_invalid_data SOURCES invalid_data_test.cc
  DEPS steplab::solvers steplab::model)
