steplab_add_test(NAME test_lip_discretization SOURCES discretization_test.cc DEPS steplab::lip)
steplab_add_test(NAME test_lip_dcm SOURCES dcm_test.cc DEPS steplab::lip)
steplab_add_test(NAME test_lip_push SOURCES push_test.cc DEPS steplab::lip)
