# Tests of the trigger layer (tsb_add_test(<layer>/<name> SRCS ... LINK ...)).
tsb_add_test(trigger/sean_network SRCS sean_network_test.cpp LINK tsb::trigger)
tsb_add_test(trigger/sean_agent SRCS sean_agent_test.cpp LINK tsb::trigger)
tsb_add_test(trigger/sean_reward SRCS sean_reward_test.cpp LINK tsb::trigger)
tsb_add_test(trigger/sean_policy SRCS sean_policy_test.cpp LINK tsb::trigger)
