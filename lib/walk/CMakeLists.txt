steplab_add_library(NAME walk ROOT lib
  SOURCES robot.cc footstep_plan.cc support_polygon.cc swing_reach.cc
  DEPS Eigen3::Eigen)
