tsb_add_layer(geometry
  SRCS se3.cpp trajectory.cpp
  DEPS tsb::util Eigen3::Eigen tsb::opencv)
