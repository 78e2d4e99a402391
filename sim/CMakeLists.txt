# sim: the Kobuki in Box2D worlds, isolation of student code, monitors and grading (C++20, no Qt).
find_package(box2d 2.4 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# The student build comes first: sim, deploy and codegen all compile student C through it.
add_subdirectory(build)

add_library(ks_sim STATIC
  src/debug_draw.cpp
  src/json.cpp
  src/resources.cpp
  src/robot_log.cpp
  src/scenario_conditions.cpp
  src/scenario_coverage.cpp
  src/scenario_propose.cpp
  src/scenario_test.cpp
  src/simulation.cpp
  src/trace.cpp
  src/world.cpp
)
add_library(ks::sim ALIAS ks_sim)
target_include_directories(ks_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE src)
target_compile_features(ks_sim PUBLIC cxx_std_20)
target_link_libraries(ks_sim PUBLIC ks::nav ks::student_build PRIVATE box2d::box2d Eigen3::Eigen)
target_compile_definitions(ks_sim PRIVATE KS_SOURCE_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources")
ks_set_warnings(ks_sim)

add_subdirectory(src/isolation)
add_subdirectory(worker)

# --- debug (issue 7): condition expressions, breakpoints, state probe, recording, why-not ---------
target_sources(ks_sim PRIVATE
  src/debug/expr.cpp
  src/debug/breakpoints.cpp
  src/debug/state_probe.cpp
  src/debug/recording.cpp
  src/debug/recording_sim.cpp
  src/debug/why_not.cpp
  src/debug/break_run.cpp
  src/debug/session.cpp
  src/debug/timeline.cpp
)
target_link_libraries(ks_sim PRIVATE ${CMAKE_DL_LIBS})
# --- end debug ------------------------------------------------------------------------------------

# Grading: monitors, suites, reports (sources listed in src/grading/CMakeLists.txt).
add_subdirectory(src/grading)
# Hardware in the loop: the virtual Kobuki (POSIX pty) for kobuki-robot and deploy.
if(NOT WIN32)
  add_subdirectory(src/virtual_kobuki)
endif()
