# tests/fuzz/suite: libFuzzer target for parseSuite; ctest runs it for 10 s on the bundled suites.
add_executable(ks_fuzz_suite fuzz_suite.cpp)
target_link_libraries(ks_fuzz_suite PRIVATE ks::sim)
target_compile_options(ks_fuzz_suite PRIVATE -fsanitize=fuzzer)
target_link_options(ks_fuzz_suite PRIVATE -fsanitize=fuzzer)
ks_set_warnings(ks_fuzz_suite)

# Seed corpus: the bundled suites, copied into a scratch corpus the fuzzer may add to.
set(ks_suite_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_test(NAME ks_fuzz_suite_prepare
         COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/corpus ${ks_suite_corpus})
set_tests_properties(ks_fuzz_suite_prepare PROPERTIES FIXTURES_SETUP ks_fuzz_suite_corpus)
add_test(NAME ks_fuzz_suite COMMAND ks_fuzz_suite -max_total_time=10 -max_len=8192 -rss_limit_mb=2048
                                    ${ks_suite_corpus})
set_tests_properties(ks_fuzz_suite PROPERTIES FIXTURES_REQUIRED ks_fuzz_suite_corpus
                     ENVIRONMENT "KS_RESOURCES_DIR=${PROJECT_SOURCE_DIR}/resources" TIMEOUT 120)
