add_executable(the_sean_bench
  the_sean_bench.cpp
  cmd_eval.cpp
  cmd_info.cpp
  cmd_map.cpp
  cmd_run.cpp
  cmd_simulate.cpp)
target_link_libraries(the_sean_bench PRIVATE tsb::eval CLI11::CLI11)
target_compile_definitions(the_sean_bench PRIVATE TSB_VERSION="${PROJECT_VERSION}")
