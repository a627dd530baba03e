tsb_add_layer(eval
  SRCS ape.cpp run_report.cpp depth_eval.cpp map_export.cpp
  DEPS tsb::pipeline
  PRIVATE_DEPS PNG::PNG)
