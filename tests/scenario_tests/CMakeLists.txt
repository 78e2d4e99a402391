# tests/scenario_tests: scenario files (loader errors, judging over rows, sensor injection) and
# 'kobuki-studio test' end to end through the real binary with the bundled scenarios.
ks_add_gtest(test_scenario_files SOURCES test_scenario_files.cpp LIBS ks::sim)
add_dependencies(test_scenario_files ks-sim-worker)
ks_add_gtest(test_cli_test SOURCES test_cli_test.cpp LIBS ks::sim)
add_dependencies(test_cli_test kobuki-studio ks-sim-worker)
target_include_directories(test_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
