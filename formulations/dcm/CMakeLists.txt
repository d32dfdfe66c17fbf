steplab_add_library(NAME dcm ROOT formulations
  SOURCES dcm_reference.cc simplified_model_control.cc step_adapter.cc
  DEPS steplab::walk steplab::model Eigen3::Eigen)
