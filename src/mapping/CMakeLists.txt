tsb_add_layer(mapping
  SRCS mapping_options.cpp
  DEPS tsb::representation
  PRIVATE_DEPS Ceres::ceres)
