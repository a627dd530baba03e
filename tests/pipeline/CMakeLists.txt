# Tests of the pipeline layer (tsb_add_test(<layer>/<name> SRCS ... LINK ...)).
