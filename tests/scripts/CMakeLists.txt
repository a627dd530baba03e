# Tests of the batch scripts (scripts/tsb, scripts/sweep.py, scripts/reproduce_tables.sh, plots).
# Included from tests/CMakeLists.txt with add_subdirectory(scripts). They use Debian's
# /usr/bin/python3 (python3-numpy, python3-scipy, python3-yaml, python3-matplotlib). Exit code 77 = skipped (the
# end-to-end ones skip while the binary lacks `simulate` or `run`).
set(TSB_PY /usr/bin/python3)
set(TSB_SCRIPTS_SCRATCH ${CMAKE_BINARY_DIR}/test_scratch/scripts)
option(TSB_TEST_SLURM "Register the single-node Slurm test (label slurm; installs slurm-wlm + munge, needs root)" ON)

# Unit tests: paper numbers vs the paper's LaTeX, evo-exact APE goldens, sweep expansion and runner,
# table generation and checks, plots (hand-made run folders; no binary).
add_test(NAME scripts/tsb_unit COMMAND ${TSB_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_tsb.py)
set_tests_properties(scripts/tsb_unit PROPERTIES TIMEOUT 300 LABELS "scripts"
                     ENVIRONMENT "TSB_SHARED_DIR=${TSB_SHARED_DATA_DIR}/..")

# End to end with the real binary: an 8-job sweep with GNU parallel, interrupted and resumed.
add_test(NAME scripts/sweep_resume
         COMMAND ${TSB_PY} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_resume_test.py $<TARGET_FILE:the_sean_bench>
                 ${TSB_SCRIPTS_SCRATCH}/sweep_resume)
set_tests_properties(scripts/sweep_resume PROPERTIES TIMEOUT 600 LABELS "scripts;e2e" SKIP_RETURN_CODE 77
                     PROCESSORS 2)

# CI table regeneration: reproduce_tables.sh --quick on twins of one sequence per dataset, checked
# against runs.csv (check_tables.py).
add_test(NAME scripts/tables_quick
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tables_quick_test.sh $<TARGET_FILE:the_sean_bench>
                 ${TSB_SCRIPTS_SCRATCH}/tables_quick)
set_tests_properties(scripts/tables_quick PROPERTIES TIMEOUT 900 LABELS "scripts;e2e;tables" SKIP_RETURN_CODE 77
                     PROCESSORS 2)

if(TSB_TEST_SLURM)
  add_test(NAME scripts/slurm
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:the_sean_bench>
                   ${TSB_SCRIPTS_SCRATCH}/slurm)
  set_tests_properties(scripts/slurm PROPERTIES TIMEOUT 900 LABELS "slurm;e2e" SKIP_RETURN_CODE 77
                       RUN_SERIAL TRUE)
endif()
