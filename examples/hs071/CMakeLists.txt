add_executable(example_hs071 main.cc)
target_link_libraries(example_hs071 PRIVATE steplab::solvers steplab::model)
target_compile_options(example_hs071 PRIVATE ${STEPLAB_WARNINGS})
