# Tests of the events layer (tsb_add_test(<layer>/<name> SRCS ... LINK ...)).
