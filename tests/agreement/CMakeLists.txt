# Native solvers against Ipopt on the whole closed loop (issue 7, "Done
# when"): every seed scenario x controller, run with --solver auto and with
# --solver ipopt in process, through the `steplab simulate` controller
# factories. One ctest entry per scenario x controller, so `ctest -j2` runs
# them side by side. IS-MPC on Ipopt costs ~25-90 ms per QP (a minute or two
# per run): label slow. The sanitizer stage of `./setup.sh test` skips them
# (-E ClosedLoopAgreement: 20x slower there, and they compare solvers; the
# same closed loops on both solvers run under the sanitizers in tests/ismpc
# and tests/dcm). The hook tests (QP observer, factory outputs) are fast.
if(TARGET steplab::cli AND TARGET steplab::qp AND TARGET steplab::footsteps)
  set(agreement_deps steplab::cli steplab::sim steplab::scenario
      steplab::footsteps steplab::solvers steplab::model)
  steplab_add_test(NAME test_agreement_closed_loop SOURCES closed_loop_agreement_test.cc
                   DEPS ${agreement_deps} LABELS slow)
  steplab_add_test(NAME test_agreement_hooks SOURCES controller_hooks_test.cc
                   DEPS ${agreement_deps})
endif()
