# sim/grading: ks::sim_grading - requirement monitors, suites, the grading engine (runs in the
# isolated worker, the state probe for "in state X" checks), portability checks and the reports.
add_library(ks_sim_grading STATIC
  src/monitor.cpp
  src/monitors_requirements.cpp
  src/monitors_performance.cpp
  src/monitors_course.cpp
  src/suite.cpp
  src/grade_report.cpp
  src/reports.cpp
  src/grade.cpp
  src/portability.cpp
)
add_library(ks::sim_grading ALIAS ks_sim_grading)
target_include_directories(ks_sim_grading PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE src)
target_link_libraries(ks_sim_grading PUBLIC ks::sim_core ks::sim_isolation ks::sim_scenarios PRIVATE ks::sim_debug)
ks_set_warnings(ks_sim_grading)
