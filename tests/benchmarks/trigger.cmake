# SEAN trigger kernels (issue 7): one decision tick and one training step of one agent, and one
# SeanPolicy tick with both agents, at 346x260 / 1000 and 640x480 / 10000 events per tick.
tsb_add_benchmark(trigger SRCS ${CMAKE_CURRENT_LIST_DIR}/sean_benchmark.cpp LINK tsb::trigger)
target_include_directories(bench_trigger PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../trigger)
