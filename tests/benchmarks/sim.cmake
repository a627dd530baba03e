# Simulator throughput (issue 4): simulator core, texture sampling, whole demo twin.
tsb_add_benchmark(sim SRCS sim_bench.cpp LINK tsb::events)
# Measurement helper: one twin generated and written, CPU time (links only the events layer).
add_executable(tsb_sim_twin sim_twin_tool.cpp)
target_link_libraries(tsb_sim_twin PRIVATE tsb::events)
