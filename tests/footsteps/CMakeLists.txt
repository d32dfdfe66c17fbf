steplab_add_test(NAME test_footsteps_unicycle SOURCES unicycle_test.cc
  DEPS steplab::footsteps steplab::walk)
steplab_add_test(NAME test_footsteps_greedy SOURCES greedy_test.cc
  DEPS steplab::footsteps steplab::walk)
steplab_add_test(NAME test_footsteps_timing SOURCES timing_test.cc
  DEPS steplab::footsteps steplab::walk steplab::model)
steplab_add_test(NAME test_footsteps_settings SOURCES settings_test.cc
  DEPS steplab::footsteps steplab::scenario)
if(TARGET steplab)
  steplab_add_test(NAME test_footsteps_plan_command SOURCES plan_command_test.cc
    DEPS steplab::footsteps nlohmann_json::nlohmann_json)
  add_dependencies(test_footsteps_plan_command steplab)
endif()
