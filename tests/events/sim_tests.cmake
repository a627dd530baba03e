# Stereo event simulator and digital twins (issue 4).
tsb_add_test(events/sim_spline SRCS sim_spline_test.cpp LINK tsb::events)
tsb_add_test(events/sim_texture SRCS sim_texture_test.cpp LINK tsb::events)
target_include_directories(test_events_sim_texture PRIVATE ${CMAKE_SOURCE_DIR}/tests)
tsb_add_test(events/sim_events SRCS sim_events_test.cpp LINK tsb::events)
target_include_directories(test_events_sim_events PRIVATE ${CMAKE_SOURCE_DIR}/tests)
tsb_add_test(events/sim_render SRCS sim_render_test.cpp LINK tsb::events)
target_include_directories(test_events_sim_render PRIVATE ${CMAKE_SOURCE_DIR}/tests)
tsb_add_test(events/sim_twin SRCS sim_twin_test.cpp LINK tsb::events)
