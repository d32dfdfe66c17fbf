steplab_add_test(NAME test_scenario_yaml_reader SOURCES yaml_reader_test.cc DEPS steplab::scenario)
steplab_add_test(NAME test_scenario_scenario SOURCES scenario_test.cc DEPS steplab::scenario)
