tsb_add_test(util/config SRCS config_test.cpp LINK tsb::util)
tsb_add_test(util/parse SRCS parse_test.cpp LINK tsb::util)
tsb_add_test(util/thread_pool SRCS thread_pool_test.cpp LINK tsb::util)
tsb_add_test(util/timer SRCS timer_test.cpp LINK tsb::util)
