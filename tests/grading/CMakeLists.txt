# tests/grading: monitors on synthetic traces, suites, reports, and the real grading path on fixtures.
ks_add_gtest(test_grading_monitors SOURCES test_monitors.cpp LIBS ks::sim)
