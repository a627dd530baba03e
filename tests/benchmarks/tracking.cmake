# Tracking benchmarks (tracking owner): one Tracker::Track() call with 2000 sampled points and
# max_iterations 10 on a synthetic negative TS, at 346x260 (MVSEC) and 640x480 (DSEC), both solvers.
tsb_add_benchmark(tracking
  SRCS tracking_benchmark.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../tracking/synthetic_scene.cpp
  LINK tsb::tracking)
target_include_directories(bench_tracking PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../tracking)
