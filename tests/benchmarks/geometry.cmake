# Geometry kernels: rectification maps (OpenCV) and the per-pixel undistortion used for ray tables.
tsb_add_benchmark(geometry SRCS ${CMAKE_CURRENT_LIST_DIR}/geometry_bench.cpp LINK tsb::geometry)
