# The figure scripts formulations/cli/plot_robot.py and plot_plants.py on the
# synthetic run directories of make_run.py (not robot runs), and make_run.py
# itself: pytest under /usr/bin/python3 (Debian: python3-pytest,
# python3-matplotlib, python3-pil, python3-numpy). Label "plots".
foreach(name make_run plot_robot plot_plants)
  add_test(NAME plots_${name}
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(plots_${name} PROPERTIES LABELS plots TIMEOUT 900)
endforeach()
