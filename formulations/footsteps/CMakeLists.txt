# Footstep planning: unicycle planner, greedy search, offline timing optimizers.
steplab_add_library(NAME footsteps ROOT formulations
  SOURCES planner_settings.cc planner_settings_yaml.cc unicycle_trajectory.cc plan_metrics.cc
          greedy_search.cc timing_problem.cc ceres_timing.cc timing_nlp.cc ipopt_timing.cc
          planner.cc scenario_planning.cc plan_output.cc
  DEPS steplab::walk steplab::scenario steplab::model steplab::ipopt Ceres::ceres Eigen3::Eigen
       nlohmann_json::nlohmann_json)
