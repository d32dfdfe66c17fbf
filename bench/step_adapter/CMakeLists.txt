# The DCM step adapter QP per solver, on QPs recorded along a closed-loop
# seed run. docs/benchmarks.md.
add_executable(bench_step_adapter step_adapter_bench.cc)
target_compile_options(bench_step_adapter PRIVATE ${STEPLAB_WARNINGS})
target_link_libraries(bench_step_adapter PRIVATE steplab_bench_common steplab::dcm
                      steplab::footsteps steplab::solvers steplab::scenario)
