# sim: the Kobuki in Box2D worlds, isolation of student code, the debugger, grading (C++20, no Qt).
# One folder per module, each its own target with its public headers in <module>/include/ks/sim/:
#
#   student_build   ks::student_build   find, shim and compile student C (also deploy, codegen)
#   core            ks::sim_core        worlds, simulation, trace, JSON reader     <- student_build
#   isolation       ks::sim_isolation   the worker process, shared memory          <- core
#   debug           ks::sim_debug       expressions, breakpoints, state probe, gdb <- core, isolation
#   (sim/src)       ks::sim_scenarios   scenario tests, coverage, proposals, robot logs <- core, isolation, debug
#   grading         ks::sim_grading     monitors, suites, grading, reports         <- core, isolation, debug, scenarios
#   virtual_kobuki  ks::virtual_kobuki  the simulated Kobuki on a pty              <- core
#   worker          ks-sim-worker       the executable student code runs in        <- core, isolation, debug
#   (this folder)   ks::sim             all of the above but the virtual Kobuki (an interface target)
#
# Consumers link ks::sim or the one module they need.
find_package(box2d 2.4 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(student_build)
add_subdirectory(core)
add_subdirectory(isolation)
add_subdirectory(debug)
add_subdirectory(worker)
if(NOT WIN32)
  add_subdirectory(virtual_kobuki)
endif()

add_library(ks_sim_scenarios STATIC
  src/robot_log.cpp
  src/scenario_conditions.cpp
  src/scenario_coverage.cpp
  src/scenario_propose.cpp
  src/scenario_test.cpp
)
add_library(ks::sim_scenarios ALIAS ks_sim_scenarios)
target_include_directories(ks_sim_scenarios PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE src)
target_link_libraries(ks_sim_scenarios PUBLIC ks::sim_core ks::sim_isolation ks::sim_debug)
ks_set_warnings(ks_sim_scenarios)

add_subdirectory(grading)

# ks::sim: every module above (all but the virtual Kobuki), for the IDE, the CLI and the tests.
add_library(ks_sim INTERFACE)
add_library(ks::sim ALIAS ks_sim)
target_link_libraries(ks_sim INTERFACE ks::sim_core ks::sim_isolation ks::sim_debug ks::sim_scenarios
                      ks::sim_grading)
