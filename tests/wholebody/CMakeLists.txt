steplab_add_test(NAME test_wholebody_model SOURCES humanoid_model_test.cc
  DEPS steplab::humanoid steplab::walk)
steplab_add_test(NAME test_wholebody_standing SOURCES standing_test.cc
  DEPS steplab::wholebody steplab::humanoid)
steplab_add_test(NAME test_wholebody_qp SOURCES wholebody_qp_test.cc
  DEPS steplab::wholebody steplab::humanoid)
steplab_wrap_malloc(test_wholebody_qp)
# Both controllers on the robot, through `steplab simulate --plant mujoco`'s
# pipeline: ~0.6 s per run in Release.
steplab_add_test(NAME test_wholebody_closed_loop SOURCES closed_loop_test.cc
  DEPS steplab::cli LABELS slow)
