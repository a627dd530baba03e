tsb_add_layer(trigger
  SRCS policies.cpp sean_network.cpp sean_agent.cpp sean_reward.cpp sean_policy.cpp sean_cost.cpp sean_options.cpp
  DEPS tsb::tracking)
