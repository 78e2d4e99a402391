# bench_grading: the navigation suite for one controller, and a batch of 30 submissions (prints figures).
add_executable(bench_grading bench_grading.cpp)
target_link_libraries(bench_grading PRIVATE ks::sim)
target_compile_definitions(bench_grading PRIVATE KS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ks_set_warnings(bench_grading)
