# tests/sim/debug: condition expressions, breakpoints, state probe, recording, why-not, --break.
ks_add_gtest(test_sim_debug
  SOURCES
    test_expr.cpp
    test_breakpoints.cpp
    test_state_probe.cpp
    test_recording.cpp
    test_why_not.cpp
    test_break_run.cpp
    test_scenario.cpp
    test_session.cpp
    test_recording_sim.cpp
    controller_fixture.cpp
    fake_kobuki.cpp
  LIBS ks::sim)
