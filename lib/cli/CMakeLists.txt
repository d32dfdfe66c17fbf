# The steplab executable: main.cc plus every *_command.cc (subcommands,
# registered with STEPLAB_REGISTER_COMMAND) and *_controller_factory.cc
# (controllers, STEPLAB_REGISTER_CONTROLLER) in this folder. Other modules
# add a file here; nothing else needs editing.
#
# The controller factories are an object library, steplab::controller_factories,
# so that other executables (bench/closed_loop, tests/agreement) build the
# controllers exactly as `steplab simulate` does: link it directly and the
# registrations come with it (sim/controller_registry.h).
file(GLOB STEPLAB_CONTROLLER_FACTORIES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*_controller_factory.cc)
add_library(steplab_controller_factories OBJECT ${STEPLAB_CONTROLLER_FACTORIES})
add_library(steplab::controller_factories ALIAS steplab_controller_factories)
target_include_directories(steplab_controller_factories PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_compile_options(steplab_controller_factories PRIVATE ${STEPLAB_WARNINGS})
target_link_libraries(steplab_controller_factories PUBLIC steplab::sim steplab::scenario
                      steplab::walk steplab::model)

file(GLOB STEPLAB_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cc)
add_executable(steplab main.cc ${STEPLAB_CLI_SOURCES})
target_include_directories(steplab PRIVATE ${PROJECT_SOURCE_DIR}/lib ${CLI11_INCLUDE_DIR})
target_compile_options(steplab PRIVATE ${STEPLAB_WARNINGS})
target_link_libraries(steplab PRIVATE steplab::controller_factories steplab::sim
                      steplab::scenario steplab::lip steplab::walk steplab::model)
foreach(lib footsteps dcm ismpc qp ipopt solvers)
  if(TARGET steplab::${lib})
    target_link_libraries(steplab PRIVATE steplab::${lib})
    target_link_libraries(steplab_controller_factories PUBLIC steplab::${lib})
  endif()
endforeach()
install(TARGETS steplab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# `steplab compare` finds the seed scenarios and its figure script in the
# source tree, or, once installed, in share/steplab.
target_compile_definitions(steplab PRIVATE STEPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           STEPLAB_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/steplab")
install(FILES plot_compare.py DESTINATION ${CMAKE_INSTALL_DATADIR}/steplab)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/scenarios DESTINATION ${CMAKE_INSTALL_DATADIR}/steplab)
install(FILES plot_sweep.py DESTINATION ${CMAKE_INSTALL_DATADIR}/steplab)

# `mpirun -n K steplab sweep ...` runs one shard per rank (lib/cli/sweep_mpi.h,
# docs/sweeps.md): built in when CMake finds MPI (OpenMPI on Debian 12:
# libopenmpi-dev, openmpi-bin). Outside mpirun nothing MPI is initialised.
find_package(MPI COMPONENTS C QUIET)
if(MPI_C_FOUND)
  target_compile_definitions(steplab PRIVATE STEPLAB_WITH_MPI=1)
  target_link_libraries(steplab PRIVATE MPI::MPI_C)
  message(STATUS "steplab sweep: MPI ${MPI_C_VERSION} built in (mpirun -n K steplab sweep ...)")
else()
  message(STATUS "steplab sweep: no MPI found, mpirun launches are refused")
endif()
