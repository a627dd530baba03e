# Dataset readers/writers (issue 3). The tests reach the internal headers of src/events
# (white-box: parsers, HDF5 helpers) and link HDF5 directly for file-level checks.
add_library(tsb_io_test_util STATIC io_test_util.cpp)
target_link_libraries(tsb_io_test_util PUBLIC tsb::events tsb_testing)

set(TSB_IO_TEST_LINK tsb::events tsb::hdf5 tsb_io_test_util)

foreach(name io_roundtrip io_errors io_fuzz io_h5py)
  tsb_add_test(events/${name} SRCS ${name}_test.cpp LINK ${TSB_IO_TEST_LINK})
  target_include_directories(test_events_${name} PRIVATE ${CMAKE_SOURCE_DIR}/src/events)
endforeach()

# Helper binary: streams large synthetic DSEC files, reads sequences (plugin-missing tests, RSS).
add_executable(tsb_events_tool events_tool.cpp)
target_link_libraries(tsb_events_tool PRIVATE tsb::events)
target_compile_definitions(tsb_events_tool PRIVATE TSB_SHARED_DATA_DIR="${TSB_SHARED_DATA_DIR}")

# End to end through the_sean_bench info and the tool (child processes, HDF5_PLUGIN_PATH).
tsb_add_test(events/io_cli SRCS io_cli_test.cpp LINK ${TSB_IO_TEST_LINK})
add_dependencies(test_events_io_cli the_sean_bench tsb_events_tool)
target_compile_definitions(test_events_io_cli PRIVATE TSB_APP_PATH="$<TARGET_FILE:the_sean_bench>"
                                                      TSB_EVENTS_TOOL_PATH="$<TARGET_FILE:tsb_events_tool>")

# libFuzzer targets (clang only): cmake -DTSB_ENABLE_FUZZERS=ON -DCMAKE_CXX_COMPILER=clang++ ...
if(TSB_ENABLE_FUZZERS)
  foreach(fuzzer fuzz_rpg_text fuzz_hdf5_readers)
    add_executable(${fuzzer} fuzz/${fuzzer}.cpp)
    target_link_libraries(${fuzzer} PRIVATE tsb::events)
    target_include_directories(${fuzzer} PRIVATE ${CMAKE_SOURCE_DIR}/src/events)
    target_compile_options(${fuzzer} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
endif()
