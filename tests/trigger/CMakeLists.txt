# Tests of the trigger layer (tsb_add_test(<layer>/<name> SRCS ... LINK ...)).
