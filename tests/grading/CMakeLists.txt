# tests/grading: monitors on synthetic traces, suites, reports, and the real grading path on fixtures.
ks_add_gtest(test_grading_monitors SOURCES test_monitors.cpp LIBS ks::sim)
ks_add_gtest(test_grading_suites SOURCES test_suites_reports.cpp LIBS ks::sim)
target_include_directories(test_grading_suites PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)
ks_add_gtest(test_grading_fixtures SOURCES test_fixtures.cpp LIBS ks::sim)
ks_add_gtest(test_grading_cli SOURCES test_cli_grade.cpp LIBS ks::sim)
target_include_directories(test_grading_cli PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)
add_dependencies(test_grading_cli kobuki-studio ks-sim-worker)
add_dependencies(test_grading_fixtures ks-sim-worker)
