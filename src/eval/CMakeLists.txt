tsb_add_layer(eval
  SRCS ape.cpp run_report.cpp depth_eval.cpp
  DEPS tsb::pipeline)
