tsb_add_layer(representation
  SRCS representation_options.cpp time_surface.cpp adaptive_accumulation.cpp
  DEPS tsb::events)
