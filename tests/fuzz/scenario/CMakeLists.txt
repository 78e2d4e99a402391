# tests/fuzz/scenario: libFuzzer target for the scenario-file loader (parseTestScenario), the
# condition compiler and the judge; ctest runs it for 10 s on the seed corpus and the bundled scenarios.
add_executable(ks_fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(ks_fuzz_scenario PRIVATE ks::sim)
target_compile_options(ks_fuzz_scenario PRIVATE -fsanitize=fuzzer)
target_link_options(ks_fuzz_scenario PRIVATE -fsanitize=fuzzer)
ks_set_warnings(ks_fuzz_scenario)
# libFuzzer writes new inputs into the first directory: keep it in the build tree, not the repo.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus_work)
add_test(NAME ks_fuzz_scenario
         COMMAND ks_fuzz_scenario -max_total_time=10 -max_len=4096 -timeout=5 -rss_limit_mb=2048
                 ${CMAKE_CURRENT_BINARY_DIR}/corpus_work ${CMAKE_CURRENT_SOURCE_DIR}/corpus
                 ${PROJECT_SOURCE_DIR}/resources/scenarios)
set_tests_properties(ks_fuzz_scenario PROPERTIES
                     ENVIRONMENT "KS_RESOURCES_DIR=${PROJECT_SOURCE_DIR}/resources" TIMEOUT 120)
