steplab_add_test(NAME test_walk_robot SOURCES robot_test.cc DEPS steplab::walk)
steplab_add_test(NAME test_walk_footstep_plan SOURCES footstep_plan_test.cc DEPS steplab::walk)
steplab_add_test(NAME test_walk_support_polygon SOURCES support_polygon_test.cc
                 DEPS steplab::walk)
steplab_add_test(NAME test_walk_swing_reach SOURCES swing_reach_test.cc DEPS steplab::walk)
