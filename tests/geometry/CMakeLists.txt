tsb_add_test(geometry/trajectory SRCS trajectory_test.cpp LINK tsb::geometry)
tsb_add_test(geometry/se3 SRCS se3_test.cpp LINK tsb::geometry)
tsb_add_test(geometry/camera SRCS camera_test.cpp LINK tsb::geometry)
tsb_add_test(geometry/calibration SRCS calibration_test.cpp LINK tsb::geometry)
