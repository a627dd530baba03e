tsb_add_layer(pipeline
  SRCS run_options.cpp
  DEPS tsb::trigger)
