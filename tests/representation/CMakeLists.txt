# Tests of the representation layer (tsb_add_test(<layer>/<name> SRCS ... LINK ...)).
