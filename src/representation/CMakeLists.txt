tsb_add_layer(representation
  SRCS representation_options.cpp
  DEPS tsb::events)
