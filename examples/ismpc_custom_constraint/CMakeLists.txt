add_executable(ismpc_custom_constraint main.cc)
target_link_libraries(ismpc_custom_constraint PRIVATE steplab::ismpc steplab::footsteps
                      steplab::sim steplab::solvers)
target_compile_options(ismpc_custom_constraint PRIVATE ${STEPLAB_WARNINGS})
target_compile_definitions(ismpc_custom_constraint PRIVATE
                           STEPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
