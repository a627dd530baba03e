# Dataset readers and writers (issue 3): DSEC (HDF5 + Blosc-zstd), MVSEC (HDF5), RPG text,
# OpenSequence and the `info` statistics. Internal headers live beside the sources.
list(APPEND TSB_EVENTS_IO_SRCS
  hdf5_util.cpp
  temp_file.cpp
  camera_stream.cpp
  dsec.cpp
  dsec_writer.cpp
  mvsec.cpp
  mvsec_writer.cpp
  rpg.cpp
  rpg_writer.cpp
  sequence.cpp
  sequence_stats.cpp)
