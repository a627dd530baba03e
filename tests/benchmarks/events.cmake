# Dataset I/O throughput (issue 3): read/write events/s per layout on self-written temp files.
tsb_add_benchmark(events_io SRCS events_io_benchmark.cpp LINK tsb::events)
target_include_directories(bench_events_io PRIVATE ${CMAKE_SOURCE_DIR}/tests/events)
