steplab_add_test(NAME test_dcm_reference SOURCES dcm_reference_test.cc DEPS steplab::dcm)
