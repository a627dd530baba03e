# Tests of the representation layer (tsb_add_test(<layer>/<name> SRCS ... LINK ...)).
tsb_add_test(representation/time_surface SRCS time_surface_test.cpp LINK tsb::representation)
tsb_add_test(representation/adaptive_accumulation SRCS adaptive_accumulation_test.cpp LINK tsb::representation)
