tsb_add_layer(tracking
  SRCS tracking_options.cpp
  DEPS tsb::mapping)
