# Google Benchmark kernels. Each group lives in its own <group>.cmake (one per layer owner) and
# calls tsb_add_benchmark(<name> SRCS ... LINK ...), building bench_<name>.
function(tsb_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SRCS;LINK" ${ARGN})
  add_executable(bench_${name} ${ARG_SRCS})
  target_link_libraries(bench_${name} PRIVATE ${ARG_LINK} benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(bench_${name} PRIVATE TSB_SHARED_DATA_DIR="${TSB_SHARED_DATA_DIR}")
endfunction()
file(GLOB TSB_BENCHMARK_GROUPS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(group ${TSB_BENCHMARK_GROUPS})
  include(${group})
endforeach()
