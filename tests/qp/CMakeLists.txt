steplab_add_test(NAME test_qp_mat_io SOURCES mat_io_test.cc DEPS steplab::qp)
target_include_directories(test_qp_mat_io PRIVATE ${MATIO_INCLUDE_DIR})
target_link_libraries(test_qp_mat_io PRIVATE ${MATIO_LIBRARY})
steplab_add_test(NAME test_qp_solvers SOURCES solvers_test.cc DEPS steplab::qp)
steplab_add_test(NAME test_qp_adapters SOURCES adapters_test.cc DEPS steplab::qp)
# Replaces the global operator new/delete: its own executable.
steplab_add_test(NAME test_qp_allocation SOURCES allocation_test.cc DEPS steplab::qp)
target_link_options(test_qp_allocation PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
steplab_add_test(NAME test_qp_maros_meszaros SOURCES maros_meszaros_test.cc DEPS steplab::qp)
