# Footstep planning: unicycle planner, greedy search, offline timing optimizers.
set(footsteps_sources
  planner_settings.cc unicycle_trajectory.cc plan_metrics.cc greedy_search.cc
  timing_problem.cc ceres_timing.cc timing_nlp.cc planner.cc)
set(footsteps_deps steplab::walk steplab::model Ceres::ceres Eigen3::Eigen)
if(TARGET steplab::scenario)
  list(APPEND footsteps_sources planner_settings_yaml.cc)
  list(APPEND footsteps_deps steplab::scenario)
endif()
if(TARGET steplab::ipopt)
  list(APPEND footsteps_sources ipopt_timing.cc)
  list(APPEND footsteps_deps steplab::ipopt)
endif()
steplab_add_library(NAME footsteps ROOT formulations
  SOURCES ${footsteps_sources}
  DEPS ${footsteps_deps} yaml-cpp)
if(NOT TARGET steplab::ipopt)
  target_compile_definitions(steplab_footsteps PRIVATE STEPLAB_FOOTSTEPS_NO_IPOPT)
endif()
