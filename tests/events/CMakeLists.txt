# Tests of the events layer: readers/writers (io_tests.cmake) and simulator (sim_tests.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/io_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim_tests.cmake OPTIONAL)
