tsb_add_layer(events
  SRCS event_types.cpp
  DEPS tsb::geometry
  PRIVATE_DEPS tsb::hdf5)
