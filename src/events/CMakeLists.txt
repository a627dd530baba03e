# The events layer: types + dataset readers/writers (io_sources.cmake) and the stereo event
# simulator / digital twins (sim/sources.cmake). Each list names files relative to this folder.
set(TSB_EVENTS_IO_SRCS event_types.cpp)
set(TSB_EVENTS_SIM_SRCS)
include(${CMAKE_CURRENT_SOURCE_DIR}/io_sources.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/sources.cmake OPTIONAL)
tsb_add_layer(events
  SRCS ${TSB_EVENTS_IO_SRCS} ${TSB_EVENTS_SIM_SRCS}
  DEPS tsb::geometry
  PRIVATE_DEPS tsb::hdf5)
