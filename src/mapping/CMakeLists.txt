tsb_add_layer(mapping
  SRCS mapping_options.cpp block_matching.cpp depth_fusion.cpp depth_problem.cpp event_selection.cpp temporal_stereo.cpp
       sgm_init.cpp mapper.cpp
  DEPS tsb::representation
  PRIVATE_DEPS Ceres::ceres)
# sqrt without errno lets the per-residual loops vectorise (IEEE sqrt is exact either way).
target_compile_options(tsb_mapping PRIVATE -fno-math-errno)
