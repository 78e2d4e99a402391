# tests/sim: the simulator core (kinematics, sensors, worlds, loader errors, trace, determinism).
# The template controller is compiled in twice under different names: each copy has its own
# function-static state, so two tests can each start it fresh in one process.
foreach(copy square golden)
  add_library(ks_test_template_${copy} OBJECT ${PROJECT_SOURCE_DIR}/resources/controllers/template.c)
  target_compile_definitions(ks_test_template_${copy} PRIVATE
    KobukiNavigationStatechart=ks_template_${copy})
  target_link_libraries(ks_test_template_${copy} PRIVATE ks::nav)
endforeach()

ks_add_gtest(ks_sim_tests
  SOURCES
    test_json.cpp
    test_world.cpp
    test_kinematics.cpp
    test_loop.cpp
    test_sensors.cpp
    test_template.cpp
    test_trace.cpp
    $<TARGET_OBJECTS:ks_test_template_square>
    $<TARGET_OBJECTS:ks_test_template_golden>
  LIBS ks::sim)

# Student code isolation (its own sub-folder, owned by the isolation part).
add_subdirectory(isolation)
# The debugger core (its own sub-folder, owned by the debug part).
add_subdirectory(debug)
# The shapes course files take, built for the simulator and the robot (ks::student_build).
add_subdirectory(shapes)
