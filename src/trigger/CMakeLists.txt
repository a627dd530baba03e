tsb_add_layer(trigger
  SRCS policies.cpp sean_network.cpp sean_agent.cpp sean_reward.cpp sean_policy.cpp sean_cost.cpp sean_options.cpp
  DEPS tsb::tracking)
# No FMA contraction in the SEAN kernels: the AVX-512 sums must round like the SSE2 baseline
# (mul, then add), so that results do not depend on the CPU (sean_network.cpp).
set_source_files_properties(sean_network.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
