add_executable(ismpc_tails main.cc)
target_link_libraries(ismpc_tails PRIVATE steplab::ismpc steplab::footsteps steplab::sim
                      steplab::solvers)
target_compile_options(ismpc_tails PRIVATE ${STEPLAB_WARNINGS})
target_compile_definitions(ismpc_tails PRIVATE STEPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
