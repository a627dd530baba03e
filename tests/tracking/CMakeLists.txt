# Tests of the tracking layer (tsb_add_test(<layer>/<name> SRCS ... LINK ...)).
