steplab_add_library(NAME model ROOT lib
  SOURCES qp_data.cc linear_constraint.cc quadratic_cost.cc nonlinear_term.cc
          problem.cc solver_options.cc derivative_checker.cc solution.cc term_checks.cc
  DEPS Eigen3::Eigen)
