add_executable(plan_walks plan_walks.cc)
target_link_libraries(plan_walks PRIVATE steplab::footsteps steplab::walk)
target_compile_options(plan_walks PRIVATE ${STEPLAB_WARNINGS})
