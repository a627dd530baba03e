tsb_add_test(pipeline/presets SRCS presets_test.cpp LINK tsb::pipeline)
