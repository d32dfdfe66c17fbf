# The Python tests (pytest, Debian python3-pytest) and the Python examples,
# run by ctest with the build tree's package on PYTHONPATH (docs/python.md).
# Absent when the module is not built (STEPLAB_SANITIZE, no pybind11).
if(NOT TARGET steplab_python)
  return()
endif()
set(python_env
  "PYTHONPATH=${STEPLAB_PYTHON_BUILD_DIR}"
  "STEPLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "STEPLAB_BINARY_DIR=${PROJECT_BINARY_DIR}"
  "MPLBACKEND=Agg")
add_test(NAME python.pytest
  COMMAND ${STEPLAB_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.pytest PROPERTIES ENVIRONMENT "${python_env}" LABELS python
                     TIMEOUT 900)

# examples/python: each must exit 0 and write its output file.
foreach(example toy_mpc ismpc_custom_constraint plot_log)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/examples/${example})
  add_test(NAME python.example.${example}
    COMMAND ${CMAKE_COMMAND} -E env ${python_env}
            sh ${CMAKE_CURRENT_SOURCE_DIR}/run_example.sh ${STEPLAB_PYTHON_EXECUTABLE}
            ${PROJECT_SOURCE_DIR}/examples/python/${example}.py ${out})
  set_tests_properties(python.example.${example} PROPERTIES LABELS python TIMEOUT 600)
endforeach()
