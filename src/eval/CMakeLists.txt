tsb_add_layer(eval
  SRCS ape.cpp
  DEPS tsb::pipeline)
