# tests/grading: monitors on synthetic traces, suites, reports, and the real grading path on fixtures.
ks_add_gtest(test_grading_monitors SOURCES test_monitors.cpp LIBS ks::sim)
ks_add_gtest(test_grading_suites SOURCES test_suites_reports.cpp LIBS ks::sim)
ks_add_gtest(test_grading_fixtures SOURCES test_fixtures.cpp LIBS ks::sim)
ks_add_gtest(test_grading_cli SOURCES test_cli_grade.cpp LIBS ks::sim)
add_dependencies(test_grading_cli kobuki-studio ks-sim-worker)
add_dependencies(test_grading_fixtures ks-sim-worker)

# Batch progress: one numbered line per submission in a pipe, a status line with an estimate on a tty.
add_test(NAME grading.batch_progress
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/grade_progress_test.sh $<TARGET_FILE:kobuki-studio>
                 ${PROJECT_SOURCE_DIR}/resources/controllers/template.c)
set_tests_properties(grading.batch_progress PROPERTIES TIMEOUT 300
                     ENVIRONMENT "KS_RESOURCES_DIR=${PROJECT_SOURCE_DIR}/resources")
target_include_directories(test_grading_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
