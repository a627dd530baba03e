# Tests of the tracking layer (tsb_add_test(<layer>/<name> SRCS ... LINK ...)).
add_library(tsb_tracking_synthetic STATIC synthetic_scene.cpp)
target_include_directories(tsb_tracking_synthetic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tsb_tracking_synthetic PUBLIC tsb::tracking)

# Solver study (convergence basin, error, iterations, time); a program, not a test.
add_executable(study_tracking_solvers tracking_solver_study.cpp)
target_link_libraries(study_tracking_solvers PRIVATE tsb_tracking_synthetic)

tsb_add_test(tracking/registration SRCS registration_test.cpp LINK tsb_tracking_synthetic)
tsb_add_test(tracking/tracker SRCS tracker_test.cpp LINK tsb_tracking_synthetic)
