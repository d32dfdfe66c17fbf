# Helpers shared by every folder's CMakeLists.txt.

set(STEPLAB_WARNINGS -Wall -Wextra -Wpedantic)
if(STEPLAB_WERROR)
  list(APPEND STEPLAB_WARNINGS -Werror)
endif()
if(STEPLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

set(STEPLAB_EXPORTED_TARGETS "" CACHE INTERNAL "")

# steplab_add_library(NAME <name> ROOT <lib|solvers|formulations>
#                     SOURCES ... DEPS ... [PRIVATE_DEPS ...])
# Defines target steplab_<name> with alias steplab::<name>. Headers in the
# folder are included as "<folder>/<file>.h" (include root = ROOT) and are
# installed under include/steplab/<folder>/.
function(steplab_add_library)
  cmake_parse_arguments(A "" "NAME;ROOT" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target steplab_${A_NAME})
  add_library(${target} ${A_SOURCES})
  add_library(steplab::${A_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${A_NAME}
                        OUTPUT_NAME steplab_${A_NAME})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/${A_ROOT}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/steplab>)
  target_link_libraries(${target} PUBLIC ${A_DEPS} PRIVATE ${A_PRIVATE_DEPS})
  target_compile_options(${target} PRIVATE ${STEPLAB_WARNINGS})
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/${A_ROOT} ${CMAKE_CURRENT_SOURCE_DIR})
  file(GLOB headers ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/steplab/${rel})
  install(TARGETS ${target} EXPORT steplabTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  set(STEPLAB_EXPORTED_TARGETS ${STEPLAB_EXPORTED_TARGETS} ${target} CACHE INTERNAL "")
endfunction()

# steplab_add_test(NAME <name> SOURCES ... DEPS ... [LABELS ...])
# A GoogleTest executable registered with ctest (one ctest entry per TEST).
function(steplab_add_test)
  cmake_parse_arguments(A "" "NAME" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE ${A_DEPS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_options(${A_NAME} PRIVATE ${STEPLAB_WARNINGS})
  target_compile_definitions(${A_NAME} PRIVATE
    STEPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" STEPLAB_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${A_NAME} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${A_LABELS}")
endfunction()

# steplab_wrap_malloc(<test target>): counts allocations with
# tests/common/counting_malloc.h (malloc/calloc/realloc wrapped by the linker).
function(steplab_wrap_malloc target)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_link_options(${target} PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc
                      -Wl,--wrap=realloc)
endfunction()

function(steplab_install_package)
  include(CMakePackageConfigHelpers)
  install(EXPORT steplabTargets NAMESPACE steplab::
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/steplab)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/steplabConfig.cmake.in
    ${PROJECT_BINARY_DIR}/steplabConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/steplab)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/steplabConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/steplabConfig.cmake
                ${PROJECT_BINARY_DIR}/steplabConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/steplab)
endfunction()
