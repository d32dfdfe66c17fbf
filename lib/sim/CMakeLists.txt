# The closed loop: LIP plant, swing foot, verdict, log, the tick pipeline
# (run.h: RunWithController, RunBuiltController, qp_observer.h), the output
# files, and the QP recorder of the benchmarks (recording_solver.h).
steplab_add_library(NAME sim ROOT lib
  SOURCES plant.cc simulation_log.cc swing_foot.cc verdict.cc plan_comparison.cc solve_stats.cc
          simulation.cc run.cc output_files.cc
  DEPS steplab::control steplab::lip steplab::walk steplab::scenario steplab::model Eigen3::Eigen
       nlohmann_json::nlohmann_json)
