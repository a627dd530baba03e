tsb_add_test(geometry/trajectory SRCS trajectory_test.cpp LINK tsb::geometry)
tsb_add_test(geometry/se3 SRCS se3_test.cpp LINK tsb::geometry)
