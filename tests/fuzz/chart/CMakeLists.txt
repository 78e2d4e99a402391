# tests/fuzz/chart: libFuzzer target for the statechart loader, plus a short ctest run on the seed corpus.
add_executable(fuzz_chart_loader fuzz_chart_loader.cpp)
target_link_libraries(fuzz_chart_loader PRIVATE ks::editor_model)
target_compile_options(fuzz_chart_loader PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_chart_loader PRIVATE -fsanitize=fuzzer)
ks_set_warnings(fuzz_chart_loader)
add_test(NAME fuzz_chart_loader_short
         COMMAND fuzz_chart_loader -max_total_time=10 -rss_limit_mb=2048
                 ${CMAKE_CURRENT_BINARY_DIR}/corpus_work ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
# libFuzzer writes new inputs into the first corpus folder: keep that one in the build tree.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus_work)
