steplab_add_test(NAME test_wholebody_model SOURCES humanoid_model_test.cc
  DEPS steplab::humanoid steplab::walk)
steplab_add_test(NAME test_wholebody_standing SOURCES standing_test.cc
  DEPS steplab::wholebody steplab::humanoid)
