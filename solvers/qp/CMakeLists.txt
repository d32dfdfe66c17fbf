# steplab's own QP solvers (sparse interior point on SuiteSparse, dense
# Goldfarb–Idnani on Eigen, primal-dual active set on SuiteSparse) and the Maros–Meszaros MAT reader/writer.
find_library(LDL_LIBRARY ldl REQUIRED)
find_package(ZLIB REQUIRED)  # mat_io: the MAT-5 structure check inflates compressed variables
steplab_add_library(NAME qp ROOT solvers
  SOURCES mat_io.cc qp_kernels.cc sparse_ldl.cc sparse_ipm_solver.cc dense_active_set_solver.cc primal_dual_active_set_solver.cc qp_solvers.cc qp_problem.cc
  DEPS steplab::model Eigen3::Eigen
  PRIVATE_DEPS ${LDL_LIBRARY} ${AMD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY} ${MATIO_LIBRARY} ZLIB::ZLIB)
target_include_directories(steplab_qp PRIVATE ${CHOLMOD_INCLUDE_DIR} ${MATIO_INCLUDE_DIR})
