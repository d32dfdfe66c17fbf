# The controller interface (control/controller.h) and what a controller
# factory builds (control/built_controller.h): below the formulations, which
# link this and not the simulator.
steplab_add_library(NAME control ROOT lib
  DEPS steplab::model steplab::walk Eigen3::Eigen)
