tsb_add_test(eval/ape SRCS ape_test.cpp LINK tsb::eval)
tsb_add_test(eval/map_export SRCS map_export_test.cpp LINK tsb::eval PNG::PNG)
