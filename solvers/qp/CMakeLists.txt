# steplab's own QP solvers (sparse interior point on SuiteSparse, dense
# Goldfarb–Idnani on Eigen, primal-dual active set on SuiteSparse):
# steplab::qp. Public: qp_solvers.h (the model::Solver adapters), the dense
# solver, qp_problem.h, qp_result.h; the factorisation and the kernels, and
# the sparse interior-point and pdas classes built on them, are internal.
find_library(LDL_LIBRARY ldl REQUIRED)
steplab_add_library(NAME qp ROOT solvers
  SOURCES qp_kernels.cc sparse_ldl.cc sparse_ipm_solver.cc dense_active_set_solver.cc primal_dual_active_set_solver.cc qp_solvers.cc qp_problem.cc
  DEPS steplab::model Eigen3::Eigen
  PRIVATE_DEPS ${LDL_LIBRARY} ${AMD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY}
  INTERNAL_HEADERS mat_io.h qp_kernels.h sparse_ldl.h sparse_ipm_solver.h
                   primal_dual_active_set_solver.h)
target_include_directories(steplab_qp PRIVATE ${CHOLMOD_INCLUDE_DIR})

# The Maros–Meszaros MAT reader/writer (mat_io.h), its own target
# steplab::mat_io: `steplab solve-qp|export-qp` and the tests read QP files;
# the solvers never do.
find_package(ZLIB REQUIRED)  # the MAT-5 structure check inflates compressed variables
steplab_add_library(NAME mat_io ROOT solvers
  SOURCES mat_io.cc
  DEPS steplab::model Eigen3::Eigen
  PRIVATE_DEPS ${MATIO_LIBRARY} ZLIB::ZLIB
  HEADERS mat_io.h)
target_include_directories(steplab_mat_io PRIVATE ${MATIO_INCLUDE_DIR})
