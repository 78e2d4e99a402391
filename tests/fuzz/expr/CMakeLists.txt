# tests/fuzz/expr: libFuzzer target for the breakpoint-condition parser, plus a short ctest run.
add_executable(fuzz_expr fuzz_expr.cpp)
target_link_libraries(fuzz_expr PRIVATE ks::sim)
target_compile_options(fuzz_expr PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_expr PRIVATE -fsanitize=fuzzer)
ks_set_warnings(fuzz_expr)
add_test(NAME fuzz_expr
  COMMAND fuzz_expr -max_total_time=10 -max_len=512 -timeout=5
          ${CMAKE_CURRENT_BINARY_DIR}/corpus_work ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
# libFuzzer writes new inputs into the first directory: keep it in the build tree, not the repo.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus_work)
