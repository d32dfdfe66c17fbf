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

# steplab_add_library(NAME <name> ROOT <lib|solvers|formulations|.>
#                     [SOURCES ...] DEPS ... [PRIVATE_DEPS ...]
#                     [HEADERS ...] [INTERNAL_HEADERS ...])
# Defines target steplab_<name> with alias steplab::<name> (an INTERFACE
# library when there are no SOURCES). Headers in the folder are included as
# "<folder>/<file>.h" (include root = ROOT) and are installed under
# include/steplab/<folder>/: HEADERS when given, else every *.h of the folder
# except INTERNAL_HEADERS (implementation details, not installed; see
# docs/architecture.md "Public and internal headers"). Installed, the target's
# include directories are include/ and include/steplab/, so that both
# <steplab/ismpc/ismpc_controller.h> and "ismpc/ismpc_controller.h" (the
# style the headers themselves use) work.
function(steplab_add_library)
  cmake_parse_arguments(A "" "NAME;ROOT" "SOURCES;DEPS;PRIVATE_DEPS;HEADERS;INTERNAL_HEADERS"
                        ${ARGN})
  set(target steplab_${A_NAME})
  if(A_SOURCES)
    add_library(${target} ${A_SOURCES})
    set(scope PUBLIC)
  else()
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  endif()
  add_library(steplab::${A_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${A_NAME})
  if(A_SOURCES)
    set_target_properties(${target} PROPERTIES OUTPUT_NAME steplab_${A_NAME})
    target_compile_options(${target} PRIVATE ${STEPLAB_WARNINGS})
  endif()
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/${A_ROOT}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/steplab>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} ${scope} ${A_DEPS})
  if(A_PRIVATE_DEPS)
    target_link_libraries(${target} PRIVATE ${A_PRIVATE_DEPS})
  endif()
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/${A_ROOT} ${CMAKE_CURRENT_SOURCE_DIR})
  if(A_HEADERS)
    list(TRANSFORM A_HEADERS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
    set(headers ${A_HEADERS})
  else()
    file(GLOB headers ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
    foreach(internal ${A_INTERNAL_HEADERS})
      if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${internal})
        message(FATAL_ERROR "steplab_add_library(${A_NAME}): no internal header ${internal}")
      endif()
      list(REMOVE_ITEM headers ${CMAKE_CURRENT_SOURCE_DIR}/${internal})
    endforeach()
  endif()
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

# steplab_check_layers(): fails the configure step when a library links one
# of a higher layer (docs/architecture.md "Layers and targets"): lib/ (0)
# below solvers/ (1) below formulations/ (2) below the application
# formulations/cli (3); and no formulation but the application links the
# simulator (steplab::sim). Checks the direct dependencies of every
# steplab_add_library target.
function(steplab_check_layers)
  foreach(target ${STEPLAB_EXPORTED_TARGETS})
    _steplab_layer(${target} rank)
    set(deps "")
    foreach(prop LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
      get_target_property(d ${target} ${prop})
      if(d)
        list(APPEND deps ${d})
      endif()
    endforeach()
    foreach(dep ${deps})
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" dep "${dep}")
      if(NOT TARGET ${dep})
        continue()
      endif()
      get_target_property(aliased ${dep} ALIASED_TARGET)
      if(aliased)
        set(dep ${aliased})
      endif()
      list(FIND STEPLAB_EXPORTED_TARGETS ${dep} known)
      if(known EQUAL -1)
        continue()
      endif()
      _steplab_layer(${dep} dep_rank)
      if(dep_rank GREATER rank)
        message(FATAL_ERROR "layering: ${target} (layer ${rank}) links ${dep} (layer "
                            "${dep_rank}); see docs/architecture.md")
      endif()
      if(rank EQUAL 2 AND dep STREQUAL "steplab_sim")
        message(FATAL_ERROR "layering: the formulation ${target} links steplab::sim; a "
                            "controller links steplab::control (docs/architecture.md)")
      endif()
    endforeach()
  endforeach()
endfunction()

function(_steplab_layer target out)
  get_target_property(dir ${target} SOURCE_DIR)
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${dir})
  if(rel MATCHES "^formulations/cli")
    set(${out} 3 PARENT_SCOPE)
  elseif(rel MATCHES "^formulations")
    set(${out} 2 PARENT_SCOPE)
  elseif(rel MATCHES "^solvers")
    set(${out} 1 PARENT_SCOPE)
  else()
    set(${out} 0 PARENT_SCOPE)
  endif()
endfunction()
