tsb_add_test(eval/ape SRCS ape_test.cpp LINK tsb::eval)
