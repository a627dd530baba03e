tsb_add_layer(trigger
  SRCS policies.cpp
  DEPS tsb::tracking)
