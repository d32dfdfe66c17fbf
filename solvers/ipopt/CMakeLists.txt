steplab_add_library(NAME ipopt ROOT solvers
  SOURCES ipopt_solver.cc ipopt_nlp.cc
  DEPS steplab::model
  PRIVATE_DEPS PkgConfig::IPOPT)
