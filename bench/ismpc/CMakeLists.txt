# IS-MPC per-tick solve times over tails x C x formulation x solver, on QPs
# recorded along closed-loop seed runs. docs/benchmarks.md.
add_executable(bench_ismpc ismpc_bench.cc)
target_compile_options(bench_ismpc PRIVATE ${STEPLAB_WARNINGS})
target_link_libraries(bench_ismpc PRIVATE steplab_bench_common steplab::ismpc steplab::dcm
                      steplab::footsteps steplab::solvers steplab::scenario)
