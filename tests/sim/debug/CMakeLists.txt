# tests/sim/debug: condition expressions, breakpoints, state probe, recording, why-not, --break.
ks_add_gtest(test_sim_debug
  SOURCES
    test_expr.cpp
  LIBS ks::sim)
