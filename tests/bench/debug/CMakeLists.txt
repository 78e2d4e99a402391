# tests/bench/debug: figures for the debugger core (condition evaluation cost per tick).
add_executable(bench_debug_expr bench_debug_expr.cpp)
target_link_libraries(bench_debug_expr PRIVATE ks::sim)
ks_set_warnings(bench_debug_expr)
