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
    test_timeline.cpp
    test_gdb_mi.cpp
    controller_fixture.cpp
    fake_kobuki.cpp
  LIBS ks::sim)

# `kobuki-studio run --break EXPR` end to end (the real binary and worker), with the isolation
# tests' checker script: exit code and output pattern.
function(ks_break_scenario name code regex)
  add_test(NAME debug.cli.${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:kobuki-studio> -DEXPECT_CODE=${code}
                   "-DEXPECT_REGEX=${regex}" "-DARGS=${ARGN}"
                   -P ${PROJECT_SOURCE_DIR}/tests/sim/isolation/run_cli.cmake)
  set_tests_properties(debug.cli.${name} PROPERTIES
    ENVIRONMENT "KS_RESOURCES_DIR=${PROJECT_SOURCE_DIR}/resources")
endfunction()
# obstacle-front: the wall's face is 0.45 m ahead, the bumper 0.175 m from the centre, so after
# Play (1.0 s pressed, released at 1.25 s) at 150 mm/s the bumper touches at about 3.1 s.
ks_break_scenario(bump_hit 0
  "held at tick [0-9]+, t = 3\\.[0-4][0-9] s.*sensors\\.bumps_wheelDrops\\.bumpCenter = 1"
  run ${PROJECT_SOURCE_DIR}/tests/fixtures/controllers/bump_turn.c --world obstacle-front
  --duration 10 --break "sensors.bumps_wheelDrops.bumpCenter")
ks_break_scenario(never_hit 4 "break: sensors\\.cliffLeft never held in 125 ticks \\(9\\.92 s\\)"
  run ${PROJECT_SOURCE_DIR}/resources/controllers/template.c --duration 10 --break "sensors.cliffLeft")
ks_break_scenario(bad_expression 2
  "--break 'sensors\\.bumpLeft': unknown field 'sensors\\.bumpLeft' at column 1; did you mean sensors\\.bumps_wheelDrops\\.bumpLeft\\?"
  run ${PROJECT_SOURCE_DIR}/resources/controllers/template.c --break "sensors.bumpLeft")
