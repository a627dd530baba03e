# Tests of the mapping layer (tsb_add_test(<layer>/<name> SRCS ... LINK ...)).
tsb_add_test(mapping/block_matching SRCS block_matching_test.cpp LINK tsb::mapping)
tsb_add_test(mapping/depth_problem SRCS depth_problem_test.cpp LINK tsb::mapping)
tsb_add_test(mapping/depth_fusion SRCS depth_fusion_test.cpp LINK tsb::mapping)
tsb_add_test(mapping/mapper SRCS mapper_test.cpp LINK tsb::mapping)
tsb_add_test(mapping/depth_eval SRCS depth_eval_test.cpp LINK tsb::eval)
tsb_add_test(mapping/mapping_configs SRCS mapping_configs_test.cpp LINK tsb::mapping)
tsb_add_test(mapping/temporal_stereo SRCS temporal_stereo_test.cpp LINK tsb::mapping)
tsb_add_test(mapping/event_selection SRCS event_selection_test.cpp LINK tsb::mapping)
