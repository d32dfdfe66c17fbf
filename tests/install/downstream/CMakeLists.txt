# A downstream project using an installed steplab (tests/install).
cmake_minimum_required(VERSION 3.22)
project(steplab_downstream LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(steplab REQUIRED)
add_executable(steplab_downstream main.cc)
target_link_libraries(steplab_downstream PRIVATE steplab::solvers steplab::model)
