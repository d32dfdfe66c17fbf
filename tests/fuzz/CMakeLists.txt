# libFuzzer targets for steplab's file readers (docs/robustness.md).
#
# A standalone project, because libFuzzer needs clang while the main build
# uses the system compiler:
#
#   cmake -S tests/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang
#   cmake --build build-fuzz -j2
#   build-fuzz/fuzz_scenario -dict=tests/fuzz/scenario.dict tests/fuzz/corpus/scenario
#
# .ci/fuzz.sh does all of this for a bounded time. The readers' sources are
# compiled here directly, instrumented for coverage and with ASan + UBSan;
# the libraries they call (yaml-cpp, matio) are the uninstrumented Debian ones.
cmake_minimum_required(VERSION 3.22)
if(NOT CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  # Reached from the main build's tests/ glob: the fuzzers are built only
  # standalone; their regression inputs are replayed by tests/robustness.
  return()
endif()
project(steplab_fuzz LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

get_filename_component(STEPLAB_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_path(MATIO_INCLUDE_DIR matio.h REQUIRED)
find_library(MATIO_LIBRARY matio REQUIRED)
find_package(ZLIB REQUIRED)

set(SANITIZERS address,undefined)
add_compile_options(-fsanitize=fuzzer-no-link,${SANITIZERS} -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -g -Wall -Wextra)

# The scenario loader: lib/scenario over lib/walk and lib/lip.
add_library(fuzz_scenario_lib STATIC
  ${STEPLAB_ROOT}/lib/walk/robot.cc
  ${STEPLAB_ROOT}/lib/walk/footstep_plan.cc
  ${STEPLAB_ROOT}/lib/walk/support_polygon.cc
  ${STEPLAB_ROOT}/lib/lip/discretization.cc
  ${STEPLAB_ROOT}/lib/lip/push.cc
  ${STEPLAB_ROOT}/lib/scenario/yaml_reader.cc
  ${STEPLAB_ROOT}/lib/scenario/scenario.cc)
target_include_directories(fuzz_scenario_lib PUBLIC ${STEPLAB_ROOT}/lib)
target_link_libraries(fuzz_scenario_lib PUBLIC Eigen3::Eigen yaml-cpp)

# The Maros–Meszaros MAT reader: solvers/qp/mat_io over lib/model/qp_data.
add_library(fuzz_mat_lib STATIC
  ${STEPLAB_ROOT}/lib/model/qp_data.cc
  ${STEPLAB_ROOT}/solvers/qp/mat_io.cc)
target_include_directories(fuzz_mat_lib PUBLIC ${STEPLAB_ROOT}/lib ${STEPLAB_ROOT}/solvers
                           PRIVATE ${MATIO_INCLUDE_DIR})
target_link_libraries(fuzz_mat_lib PUBLIC Eigen3::Eigen ${MATIO_LIBRARY} ZLIB::ZLIB)

function(steplab_add_fuzzer name source lib)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${lib})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${SANITIZERS})
endfunction()

steplab_add_fuzzer(fuzz_scenario scenario_fuzzer.cc fuzz_scenario_lib)
steplab_add_fuzzer(fuzz_mat mat_fuzzer.cc fuzz_mat_lib)

# Not a fuzzer: writes uncompressed copies of MAT files for the seed corpus.
add_executable(mat_seed_tool mat_seed_tool.cc)
target_link_libraries(mat_seed_tool PRIVATE fuzz_mat_lib)
target_link_options(mat_seed_tool PRIVATE -fsanitize=${SANITIZERS})
