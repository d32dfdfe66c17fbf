# Shared benchmark helpers (bench_common.h) and the whole closed loop per
# controller (closed_loop_bench.cc). docs/benchmarks.md.
add_library(steplab_bench_common INTERFACE)
target_include_directories(steplab_bench_common INTERFACE ${PROJECT_SOURCE_DIR}/bench)
target_compile_definitions(steplab_bench_common INTERFACE
  STEPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The controllers as `steplab simulate` builds them: steplab::cli's factories
# (cli/controller_registry.h links the built-in ones in).
target_link_libraries(steplab_bench_common INTERFACE benchmark::benchmark steplab::sim
                      steplab::model steplab::cli)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop_bench.cc)
  add_executable(bench_closed_loop closed_loop_bench.cc)
  target_compile_options(bench_closed_loop PRIVATE ${STEPLAB_WARNINGS})
  target_link_libraries(bench_closed_loop PRIVATE steplab_bench_common steplab::ismpc
                        steplab::dcm steplab::footsteps steplab::solvers steplab::scenario)
endif()
