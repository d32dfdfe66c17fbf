add_executable(dcm_step_adapter main.cc)
target_link_libraries(dcm_step_adapter PRIVATE steplab::dcm steplab::footsteps steplab::sim
                      steplab::scenario)
target_compile_options(dcm_step_adapter PRIVATE ${STEPLAB_WARNINGS})
target_compile_definitions(dcm_step_adapter PRIVATE STEPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
