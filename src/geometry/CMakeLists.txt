tsb_add_layer(geometry
  SRCS se3.cpp trajectory.cpp camera.cpp stereo_rig.cpp calibration_io.cpp
  DEPS tsb::util Eigen3::Eigen tsb::opencv)
