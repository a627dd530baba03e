# Mapping and representation kernels (issue 5): TS render, one mapping step, LM vs Ceres refinement.
tsb_add_benchmark(mapping SRCS ${CMAKE_CURRENT_LIST_DIR}/mapping_bench.cpp LINK tsb::mapping Ceres::ceres)
