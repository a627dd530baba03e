tsb_add_layer(eval
  SRCS ape.cpp run_report.cpp
  DEPS tsb::pipeline)
