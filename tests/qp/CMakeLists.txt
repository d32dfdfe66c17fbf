steplab_add_test(NAME test_qp_mat_io SOURCES mat_io_test.cc DEPS steplab::qp steplab::mat_io)
target_include_directories(test_qp_mat_io PRIVATE ${MATIO_INCLUDE_DIR})
target_link_libraries(test_qp_mat_io PRIVATE ${MATIO_LIBRARY})
steplab_add_test(NAME test_qp_solvers SOURCES solvers_test.cc DEPS steplab::qp)
steplab_add_test(NAME test_qp_adapters SOURCES adapters_test.cc DEPS steplab::qp)
# Counts allocations (tests/common/counting_malloc.h): its own executable.
steplab_add_test(NAME test_qp_allocation SOURCES allocation_test.cc DEPS steplab::qp steplab::solvers)
steplab_wrap_malloc(test_qp_allocation)
steplab_add_test(NAME test_qp_maros_meszaros SOURCES maros_meszaros_test.cc DEPS steplab::qp steplab::mat_io)
steplab_add_test(NAME test_qp_dense_warm_start SOURCES dense_warm_start_test.cc DEPS steplab::qp steplab::mat_io)
steplab_add_test(NAME test_qp_sparse_ldl SOURCES sparse_ldl_test.cc DEPS steplab::qp)
steplab_add_test(NAME test_qp_pdas SOURCES pdas_test.cc DEPS steplab::qp)
# pdas along closed-loop IS-MPC runs, against the sparse solver (seconds).
if(TARGET steplab::ismpc)
  steplab_add_test(NAME test_qp_ismpc_pdas SOURCES ismpc_pdas_test.cc
                   DEPS steplab::qp steplab::ismpc steplab::footsteps steplab::sim steplab::solvers
                   LABELS slow)
endif()
