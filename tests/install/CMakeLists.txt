# Installs this build tree to a temporary prefix and builds and runs a tiny
# downstream project against it with find_package(steplab).
add_test(NAME test_install_downstream
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.sh
          ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/downstream
          ${CMAKE_BUILD_TYPE} $<BOOL:${STEPLAB_SANITIZE}>)
set_tests_properties(test_install_downstream PROPERTIES LABELS install TIMEOUT 600)
