# The whole-body QP (wholebody_qp.h) and the walking tasks that feed it from a
# controller's command (wholebody_walker.h, swing_trajectory.h); docs/wholebody.md.
steplab_add_library(NAME wholebody ROOT formulations
  SOURCES wholebody_qp.cc wholebody_walker.cc
  DEPS steplab::humanoid steplab::model steplab::control steplab::walk steplab::solvers
       Eigen3::Eigen)
