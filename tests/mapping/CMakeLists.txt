# Tests of the mapping layer (tsb_add_test(<layer>/<name> SRCS ... LINK ...)).
