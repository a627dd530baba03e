# End-to-end checks of the binary's behaviour (exit codes, messages, golden outputs).
add_test(NAME cli/eval COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/eval_cli_test.sh $<TARGET_FILE:the_sean_bench>
         ${TSB_SHARED_DATA_DIR} ${CMAKE_BINARY_DIR}/test_scratch/cli_eval)
set_tests_properties(cli/eval PROPERTIES TIMEOUT 120)
