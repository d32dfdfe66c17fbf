add_executable(example_lip_trajectory main.cc)
target_link_libraries(example_lip_trajectory PRIVATE steplab::solvers steplab::model)
target_compile_options(example_lip_trajectory PRIVATE ${STEPLAB_WARNINGS})
