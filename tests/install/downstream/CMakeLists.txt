# A downstream project using an installed steplab (tests/install): every
# *.cc here is its own executable, linked with the whole installed steplab
# (steplab::cli brings every layer), and run by run_install_test.sh with the
# scenario examples/scenarios/seed_push_sagittal.yaml as argv[1]. The list of
# executables is written to executables.txt for the script.
cmake_minimum_required(VERSION 3.22)
project(steplab_downstream LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(steplab REQUIRED)
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(SORT sources)
set(executables "")
foreach(src ${sources})
  get_filename_component(stem ${src} NAME_WE)
  if(stem STREQUAL "main")
    set(exe steplab_downstream)  # the first downstream program's name, kept
  else()
    set(exe downstream_${stem})
  endif()
  add_executable(${exe} ${src})
  target_compile_options(${exe} PRIVATE -Wall -Wextra)
  target_link_libraries(${exe} PRIVATE steplab::cli steplab::solvers steplab::model)
  string(APPEND executables "${exe}\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/executables.txt "${executables}")
