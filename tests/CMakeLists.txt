# Test support library: shared-data paths, temporary directories, Eigen matchers.
add_library(tsb_testing STATIC testing/test_utils.cpp)
target_include_directories(tsb_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tsb_testing PUBLIC tsb::util GTest::gtest GTest::gmock)
target_compile_definitions(tsb_testing PUBLIC
  TSB_SHARED_DATA_DIR="${TSB_SHARED_DATA_DIR}"
  TSB_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TSB_BINARY_DIR="${CMAKE_BINARY_DIR}")

# tsb_add_test(<layer>/<name> SRCS ... LINK ... [LABELS ...])
# builds test_<layer>_<name> and registers its GoogleTest cases as "<layer>/<name>.<Suite>.<Case>".
function(tsb_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SRCS;LINK;LABELS" ${ARGN})
  string(REPLACE "/" "_" target "test_${name}")
  add_executable(${target} ${ARG_SRCS})
  target_link_libraries(${target} PRIVATE ${ARG_LINK} tsb_testing GTest::gtest_main)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${target}
    TEST_PREFIX "${name}."
    DISCOVERY_MODE PRE_TEST
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}")
endfunction()

add_subdirectory(util)
add_subdirectory(geometry)
add_subdirectory(events)
add_subdirectory(representation)
add_subdirectory(mapping)
add_subdirectory(tracking)
add_subdirectory(trigger)
add_subdirectory(pipeline)
add_subdirectory(eval)
add_subdirectory(cli)
add_subdirectory(scripts)
