# sim: the Kobuki in Box2D worlds, isolation of student code, the debugger, grading (C++20, no Qt).
# One folder per module, each its own target with its public headers in <module>/include/ks/sim/:
#
#   student_build   ks::student_build   find, shim and compile student C (also deploy, codegen)
#   core            ks::sim_core        worlds, simulation, trace, JSON reader     <- student_build
#   isolation       ks::sim_isolation   the worker process, shared memory          <- core
#   debug           ks::sim_debug       expressions, breakpoints, state probe, gdb <- core, isolation
#   grading         ks::sim_grading     monitors, suites, grading, reports         <- core, isolation, debug
#   virtual_kobuki  ks::virtual_kobuki  the simulated Kobuki on a pty              <- core
#   worker          ks-sim-worker       the executable student code runs in        <- core, isolation, debug
#   (this folder)   ks::sim             scenario tests (+ proposals), robot logs       <- all of the above
#
# Consumers link ks::sim (everything but the virtual Kobuki) or the one module they need.
find_package(box2d 2.4 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(student_build)
add_subdirectory(core)
add_subdirectory(isolation)
add_subdirectory(debug)
add_subdirectory(grading)
add_subdirectory(worker)
if(NOT WIN32)
  add_subdirectory(virtual_kobuki)
endif()

add_library(ks_sim STATIC
  src/robot_log.cpp
  src/scenario_propose.cpp
  src/scenario_propose.cpp
  src/scenario_test.cpp
)
add_library(ks::sim ALIAS ks_sim)
target_include_directories(ks_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE src)
target_compile_features(ks_sim PUBLIC cxx_std_20)
target_link_libraries(ks_sim PUBLIC ks::sim_core ks::sim_isolation ks::sim_debug ks::sim_grading)
ks_set_warnings(ks_sim)
