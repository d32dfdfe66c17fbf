# The solver registry (steplab::solvers, header "solvers/registry.h"):
# back-ends by name. The back-ends live in solvers/ipopt and solvers/qp, each
# with its own CMakeLists.txt, added before this folder by the top level;
# this file defines only the registry. (ROOT is the repository root so that
# the header is included as "solvers/registry.h", as model/solver.h says.)
steplab_add_library(NAME solvers ROOT .
  SOURCES registry.cc
  DEPS steplab::model steplab::ipopt)
# steplab's own QP solvers, when they are built and provide their
# model::Solver adapters.
if(TARGET steplab::qp AND EXISTS ${PROJECT_SOURCE_DIR}/solvers/qp/qp_solvers.h)
  target_link_libraries(steplab_solvers PRIVATE steplab::qp)
  target_compile_definitions(steplab_solvers PRIVATE STEPLAB_HAVE_QP)
endif()
