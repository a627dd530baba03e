# Simulator throughput (issue 4): simulator core, texture sampling, whole demo twin.
tsb_add_benchmark(sim SRCS sim_bench.cpp LINK tsb::events)
