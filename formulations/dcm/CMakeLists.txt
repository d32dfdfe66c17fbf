# The DCM three-layer controller with the step adapter (docs/dcm-controller.md).
steplab_add_library(NAME dcm ROOT formulations
  SOURCES dcm_reference.cc simplified_model_control.cc step_adapter.cc replanning_rule.cc
          vrp_monitor.cc dcm_settings.cc dcm_controller.cc dcm_from_scenario.cc
  DEPS steplab::control steplab::scenario steplab::walk steplab::model Eigen3::Eigen
  PRIVATE_DEPS steplab::footsteps steplab::solvers)
