# Sweeps: expansion unit tests, and the end-to-end contract (single process against
# shards through GNU parallel, resume, a failing run inside a sweep).
add_executable(tl_sweep_tests sweep_test.cpp)
target_link_libraries(tl_sweep_tests PRIVATE tl_core GTest::gtest_main tl_warnings)
target_compile_definitions(tl_sweep_tests PRIVATE TL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tl_sweep_tests DISCOVERY_TIMEOUT 60)

add_test(NAME sweep/end_to_end COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_e2e.sh
         $<TARGET_FILE:tractionlab> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sweep-e2e)
set_tests_properties(sweep/end_to_end PROPERTIES TIMEOUT 120 LABELS sweep)

# Real Slurm (munged, slurmctld, slurmd on localhost): job arrays of every shape and
# a resubmitted task; skipped (77) where Slurm cannot start (not root, not installed).
add_test(NAME sweep/slurm_e2e COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_e2e.sh
         $<TARGET_FILE:tractionlab> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/slurm-e2e)
set_tests_properties(sweep/slurm_e2e PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS "sweep;slurm" RUN_SERIAL TRUE)

# The SQLite results store: equal to the folders store, shards merged, SIGKILL resume,
# corrupt and foreign databases refused, per-run output estimate, sweep --plan.
add_test(NAME sweep/store_e2e COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/store_e2e.sh
         $<TARGET_FILE:tractionlab> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/store-e2e)
set_tests_properties(sweep/store_e2e PROPERTIES TIMEOUT 300 LABELS sweep)
