# One test executable per *_test.cc here, each running the steplab program
# (STEPLAB_EXE) as a user would, or calling steplab::cli in process.
if(TARGET steplab)
  file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
  foreach(src ${cli_tests})
    get_filename_component(stem ${src} NAME_WE)
    string(REGEX REPLACE "_test$" "" stem ${stem})
    set(name test_cli_${stem})
    steplab_add_test(NAME ${name} SOURCES ${src} DEPS steplab::cli)
    target_compile_definitions(${name} PRIVATE STEPLAB_EXE="$<TARGET_FILE:steplab>")
    add_dependencies(${name} steplab)
  endforeach()
endif()
