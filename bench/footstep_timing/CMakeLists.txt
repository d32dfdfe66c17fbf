# The footstep-timing problem: greedy search, Ceres and Ipopt. docs/benchmarks.md.
add_executable(bench_footstep_timing footstep_timing_bench.cc)
target_compile_options(bench_footstep_timing PRIVATE ${STEPLAB_WARNINGS})
target_link_libraries(bench_footstep_timing PRIVATE steplab_bench_common steplab::footsteps
                      steplab::scenario)
