tsb_add_layer(tracking
  SRCS tracking_options.cpp registration.cpp tracker.cpp
  DEPS tsb::mapping)
