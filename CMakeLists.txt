cmake_minimum_required(VERSION 3.22)
project(steplab VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Humanoid push-recovery controllers as sparse QP/NLP formulations")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STEPLAB_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(STEPLAB_BUILD_TESTS "Build the tests" ON)
option(STEPLAB_BUILD_BENCH "Build the benchmarks" ON)
option(STEPLAB_BUILD_EXAMPLES "Build the examples" ON)
option(STEPLAB_WERROR "Treat warnings as errors" OFF)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(SteplabHelpers)
include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 QUIET)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(AMD_LIBRARY amd REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
find_path(MATIO_INCLUDE_DIR matio.h REQUIRED)
find_library(MATIO_LIBRARY matio REQUIRED)

# Layers, bottom-up (docs/architecture.md "Layers and targets"). Each
# folder's CMakeLists.txt defines steplab::<name>; lib/ depends on nothing
# above it, formulations/cli (the application) is the only code that
# depends on the formulations.
foreach(dir lib/model lib/walk lib/control lib/lip lib/scenario lib/sim lib/humanoid
            solvers/ipopt solvers/qp solvers
            formulations/footsteps formulations/dcm formulations/ismpc
            formulations/wholebody formulations/cli formulations/python)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
steplab_check_layers()

if(STEPLAB_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(STEPLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STEPLAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()

steplab_install_package()
