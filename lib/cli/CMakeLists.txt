# The steplab executable: main.cc plus every *_command.cc (subcommands,
# registered with STEPLAB_REGISTER_COMMAND) and *_controller_factory.cc
# (controllers, STEPLAB_REGISTER_CONTROLLER) in this folder. Other modules
# add a file here; nothing else needs editing.
file(GLOB STEPLAB_CLI_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/*_controller_factory.cc)
add_executable(steplab main.cc ${STEPLAB_CLI_SOURCES})
target_include_directories(steplab PRIVATE ${PROJECT_SOURCE_DIR}/lib ${CLI11_INCLUDE_DIR})
target_compile_options(steplab PRIVATE ${STEPLAB_WARNINGS})
target_link_libraries(steplab PRIVATE steplab::sim steplab::scenario steplab::lip
                      steplab::walk steplab::model)
foreach(lib footsteps dcm ismpc qp ipopt solvers)
  if(TARGET steplab::${lib})
    target_link_libraries(steplab PRIVATE steplab::${lib})
  endif()
endforeach()
install(TARGETS steplab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
