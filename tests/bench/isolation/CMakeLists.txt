# bench_isolation: compile+start time and isolated real-time factor (prints figures; not a test).
add_executable(bench_isolation bench_isolation.cpp)
target_link_libraries(bench_isolation PRIVATE ks::sim ${CMAKE_DL_LIBS})
target_compile_definitions(bench_isolation PRIVATE KS_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench_isolation ks-sim-worker)
ks_set_warnings(bench_isolation)
