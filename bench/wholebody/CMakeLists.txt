# The whole-body QP of the humanoid alone, per contact set and solver, on
# states recorded along a weight shift and one step; and the closed loop on
# the robot (MuJoCo included) per controller. docs/benchmarks.md.
add_executable(bench_wholebody wholebody_bench.cc)
target_compile_options(bench_wholebody PRIVATE ${STEPLAB_WARNINGS})
target_link_libraries(bench_wholebody PRIVATE steplab_bench_common steplab::wholebody
                      steplab::humanoid steplab::solvers steplab::scenario)
