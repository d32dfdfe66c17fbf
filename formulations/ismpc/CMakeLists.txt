steplab_add_library(NAME ismpc ROOT formulations
  SOURCES ismpc_settings.cc horizon.cc tails.cc stability_constraint.cc
          feasibility_region.cc step_timing_adaptation.cc step_reach.cc
          formulation_util.cc ismpc_formulation.cc zmp_velocity_formulation.cc
          condensed_formulation.cc sparse_formulation.cc offset_formulation.cc ismpc_problem.cc
          support_frame.cc ismpc_controller.cc
          affine_expression.cc quantities.cc user_constraint.cc
  DEPS steplab::model steplab::walk steplab::lip steplab::scenario steplab::control Eigen3::Eigen
  # The three formulations' classes: made by MakeIsmpcFormulation, used
  # through IsmpcFormulation (ismpc_formulation.h).
  INTERNAL_HEADERS formulation_util.h zmp_velocity_formulation.h condensed_formulation.h
                   sparse_formulation.h offset_formulation.h)
