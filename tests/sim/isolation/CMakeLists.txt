# tests/sim/isolation: student code compiled and run in ks-sim-worker; the headless 'kobuki-studio run'.
ks_add_gtest(test_sim_isolation SOURCES test_isolation.cpp test_debug_worker.cpp test_gdb_session.cpp
             test_sandbox.cpp LIBS ks::sim)
add_dependencies(test_sim_isolation ks-sim-worker)
# A robot log replayed into a controller in the worker (RunSpec::inputRows).
# ... and, through the real binary, `kobuki-studio replay LOG CHART.scxml`.
ks_add_gtest(test_sim_log_replay SOURCES test_log_replay.cpp LIBS ks::sim)
add_dependencies(test_sim_log_replay ks-sim-worker kobuki-studio)
target_compile_definitions(test_sim_log_replay PRIVATE KS_TEST_STUDIO_BIN="$<TARGET_FILE:kobuki-studio>")

# Scenario tests: the real binary, its exit code and its output.
set(ks_faults ${PROJECT_SOURCE_DIR}/tests/fixtures/controllers/faults)
function(ks_cli_scenario name code regex)
  add_test(NAME isolation.cli.${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:kobuki-studio> -DEXPECT_CODE=${code}
                   "-DEXPECT_REGEX=${regex}" "-DARGS=${ARGN}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
  set_tests_properties(isolation.cli.${name} PROPERTIES
    ENVIRONMENT "KS_RESOURCES_DIR=${PROJECT_SOURCE_DIR}/resources")
endfunction()
ks_cli_scenario(template 0 "real-time factor.*final pose.*distance.*bumps 0, cliffs 0, wheel drops 0.*completed at t = 20.00 s"
  run ${PROJECT_SOURCE_DIR}/resources/controllers/template.c --duration 20)
ks_cli_scenario(crash 3 "abnormal termination at t = [0-9.]+ s \\(SIGSEGV: segmentation fault\\)"
  run ${ks_faults}/crash.c --duration 10)
ks_cli_scenario(compile_error 2 "broken.c:[0-9]+:[0-9]+: error"
  run ${CMAKE_CURRENT_SOURCE_DIR}/broken/broken.c)
ks_cli_scenario(bad_world 2 "no-such-world"
  run ${PROJECT_SOURCE_DIR}/resources/controllers/template.c --world no-such-world)
ks_cli_scenario(demo 0 "real-time factor" --headless)
ks_cli_scenario(json 0 "\"end\": \"completed\".*\"ticks\": 63,"
  run ${PROJECT_SOURCE_DIR}/resources/controllers/template.c --duration 5 --json)
ks_cli_scenario(exit_fixture 3 "abnormal termination at t = [0-9.]+ s \\(the controller called exit\\(3\\)\\).*last sensor packet"
  run ${ks_faults}/exit.c --world obstacle-front --duration 10)
ks_cli_scenario(bad_press 2 "--press 'B7@1'"
  run ${PROJECT_SOURCE_DIR}/resources/controllers/template.c --press B7@1)
ks_cli_scenario(help 0 "Exit codes: 0 completed.*3 abnormal termination.*--profile robot.cybersim" run --help)

# A statechart is accepted wherever a .c is: the bundled template chart drives exactly like template.c.
foreach(profile robot cybersim)
  add_test(NAME isolation.cli.chart_equals_c_${profile}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:kobuki-studio>
                   -DA=${PROJECT_SOURCE_DIR}/resources/controllers/template.c
                   -DB=${PROJECT_SOURCE_DIR}/resources/charts/template.scxml
                   "-DOPTS=--duration 30 --world empty --profile ${profile}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_runs.cmake)
  set_tests_properties(isolation.cli.chart_equals_c_${profile} PROPERTIES
    ENVIRONMENT "KS_RESOURCES_DIR=${PROJECT_SOURCE_DIR}/resources")
endforeach()
ks_cli_scenario(missing_chart 2 "no-such-chart.scxml: error: no such statechart file"
  run ${PROJECT_SOURCE_DIR}/resources/charts/no-such-chart.scxml)
# The worker reads the controller's state (template shape) into every row: --break can name it.
ks_cli_scenario(break_on_state 0 "held at tick [0-9]+, t = [0-9.]+ s, state TURN"
  run ${PROJECT_SOURCE_DIR}/resources/controllers/template.c --duration 10 --break "state == TURN")
# --break stops the worker at the hit: a break at 2 s of a 600 s run simulates a few dozen ticks
# (2 s = 25 ticks plus at most two 64-tick chunks in flight), not 7,500.
ks_cli_scenario(break_stops_early 0 "\"hit\": true, \"tick\": 25,.*\"end\": \"stopped at break\", \"ticks_simulated\": ([2-9][0-9]|1[0-5][0-9])}"
  run ${PROJECT_SOURCE_DIR}/resources/controllers/template.c --duration 600 --break "t >= 2" --json)
# Controller statics can be named in EXPR: the template stores netAngle when a turn starts.
ks_cli_scenario(break_on_variable 0 "held at tick [0-9]+, t = [0-9.]+ s, state DRIVE"
  run ${PROJECT_SOURCE_DIR}/resources/controllers/template.c --duration 30 --break "angleAtManeuverStart != 0")

# The sandbox through the real binary: a blocked call is abnormal termination (exit 3) naming the
# attempt; the memory limit is --memory-mib; grade fails R4c with the same sentence.
set(ks_hostile ${PROJECT_SOURCE_DIR}/tests/fixtures/controllers/hostile)
ks_cli_scenario(sandbox_read_passwd 3
  "abnormal termination at t = 0\\.72 s: the controller tried to open /etc/passwd \\(not allowed in the simulator\\)"
  run ${ks_hostile}/read_passwd.c --duration 5)
ks_cli_scenario(sandbox_memory_limit 3
  "abnormal termination at t = [0-9.]+ s: memory limit of 128 MiB exceeded"
  run ${ks_hostile}/memory_hog.c --duration 30 --watchdog-ms 2000 --memory-mib 128)
ks_cli_scenario(sandbox_bad_memory 2 "--memory-mib must be 0 \\(no limit\\)"
  run ${ks_hostile}/memory_hog.c --memory-mib -5)
ks_cli_scenario(sandbox_grade_r4c 1
  "R4c abnormal termination +F1/1 +fail.*the controller tried to open /etc/passwd \\(not allowed in the simulator\\)"
  grade ${ks_hostile}/read_passwd.c --scenario open-floor --seeds 1)

# The compile of student code is confined (Landlock + the shim's include checks): hostile compile
# fixtures in tests/fixtures/controllers/hostile/compile, through ks::student_build and the binary.
ks_add_gtest(test_compile_sandbox SOURCES test_compile_sandbox.cpp LIBS ks::sim)
target_compile_definitions(test_compile_sandbox PRIVATE KS_CLI_EXE="$<TARGET_FILE:kobuki-studio>")
add_dependencies(test_compile_sandbox ks-sim-worker kobuki-studio)
