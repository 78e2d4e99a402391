# tests/fuzz/world: libFuzzer target for parseWorld; ctest runs it for 10 s on the bundled worlds.
add_executable(ks_fuzz_world fuzz_world.cpp)
target_link_libraries(ks_fuzz_world PRIVATE ks::sim)
target_compile_options(ks_fuzz_world PRIVATE -fsanitize=fuzzer)
target_link_options(ks_fuzz_world PRIVATE -fsanitize=fuzzer)
ks_set_warnings(ks_fuzz_world)

# Seed corpus: the bundled worlds, copied into a scratch corpus the fuzzer may add to.
set(ks_world_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_test(NAME ks_fuzz_world_prepare
         COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/resources/worlds ${ks_world_corpus})
set_tests_properties(ks_fuzz_world_prepare PROPERTIES FIXTURES_SETUP ks_fuzz_world_corpus)
add_test(NAME ks_fuzz_world COMMAND ks_fuzz_world -max_total_time=10 -max_len=8192 -rss_limit_mb=2048
                                    ${ks_world_corpus})
set_tests_properties(ks_fuzz_world PROPERTIES FIXTURES_REQUIRED ks_fuzz_world_corpus
                     ENVIRONMENT "KS_RESOURCES_DIR=${PROJECT_SOURCE_DIR}/resources" TIMEOUT 120)
