steplab_add_library(NAME lip ROOT lib
  SOURCES discretization.cc push.cc
  DEPS steplab::walk Eigen3::Eigen)
