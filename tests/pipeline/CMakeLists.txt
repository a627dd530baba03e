tsb_add_test(pipeline/presets SRCS presets_test.cpp LINK tsb::pipeline)

# End-to-end `run` on a 1 s simulated twin: determinism across thread counts and a loose accuracy
# bound (run_cli_test.sh). The twin is simulated once (fixture).
set(TSB_PIPELINE_SCRATCH ${CMAKE_BINARY_DIR}/test_scratch/pipeline_run)
foreach(mode twin determinism accuracy oracle sean_timing maps prior_cap print_config option_bounds failed_run interrupt)
  add_test(NAME pipeline/run_${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_cli_test.sh $<TARGET_FILE:the_sean_bench> ${TSB_PIPELINE_SCRATCH} ${mode})
  set_tests_properties(pipeline/run_${mode} PROPERTIES TIMEOUT 180)
endforeach()
set_tests_properties(pipeline/run_twin PROPERTIES FIXTURES_SETUP pipeline_twin)
set_tests_properties(pipeline/run_determinism PROPERTIES FIXTURES_REQUIRED pipeline_twin FIXTURES_SETUP pipeline_run)
set_tests_properties(pipeline/run_accuracy PROPERTIES FIXTURES_REQUIRED "pipeline_twin;pipeline_run")
set_tests_properties(pipeline/run_oracle PROPERTIES FIXTURES_REQUIRED "pipeline_twin;pipeline_run")
set_tests_properties(pipeline/run_sean_timing PROPERTIES FIXTURES_REQUIRED pipeline_twin)
set_tests_properties(pipeline/run_maps PROPERTIES FIXTURES_REQUIRED pipeline_twin)
set_tests_properties(pipeline/run_prior_cap PROPERTIES FIXTURES_REQUIRED pipeline_twin)
set_tests_properties(pipeline/run_print_config PROPERTIES FIXTURES_REQUIRED pipeline_twin)
set_tests_properties(pipeline/run_failed_run PROPERTIES FIXTURES_REQUIRED pipeline_twin)
set_tests_properties(pipeline/run_option_bounds PROPERTIES FIXTURES_REQUIRED pipeline_twin)
# Not on the twin, but in the same scratch folder, which run_twin clears: never at the same time.
set_tests_properties(pipeline/run_interrupt PROPERTIES FIXTURES_REQUIRED pipeline_twin)

# Corrupted copies of the same twin (seeded): clean one-line errors, exit 1/2, earlier results in
# --out untouched by every failed run (corrupt_inputs_test.py).
add_test(NAME pipeline/corrupt_inputs
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/corrupt_inputs_test.py $<TARGET_FILE:the_sean_bench>
                 ${TSB_PIPELINE_SCRATCH}/twin ${TSB_PIPELINE_SCRATCH}/corrupt 16 1)
set_tests_properties(pipeline/corrupt_inputs PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED pipeline_twin)

# A seeded sample of scripts/fuzz_options.py (every numeric option key at extreme values): each run
# either runs or is a config error, none crashes or hangs.
add_test(NAME pipeline/fuzz_options
         COMMAND /usr/bin/python3 -B ${CMAKE_SOURCE_DIR}/scripts/fuzz_options.py ${TSB_PIPELINE_SCRATCH}/twin
                 --binary $<TARGET_FILE:the_sean_bench> --sample 120 --seed 1 --jobs 1 --timeout 60 --duration 0.2)
set_tests_properties(pipeline/fuzz_options PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED pipeline_twin)
