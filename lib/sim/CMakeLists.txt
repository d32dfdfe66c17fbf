steplab_add_library(NAME sim ROOT lib
  SOURCES plant.cc simulation_log.cc swing_foot.cc verdict.cc plan_comparison.cc solve_stats.cc
          controller_registry.cc plan_provider.cc simulation.cc run.cc output_files.cc
  DEPS steplab::lip steplab::walk steplab::scenario steplab::model Eigen3::Eigen
       nlohmann_json::nlohmann_json)
