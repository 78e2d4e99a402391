# sim/core: ks::sim_core - the Kobuki in Box2D worlds: world files, the simulation step, the trace,
# debug drawing and the JSON reader with positions. Depends on nav and the student build's
# Diagnostic only; every other sim module builds on it.
add_library(ks_sim_core STATIC
  src/debug_draw.cpp
  src/json.cpp
  src/resources.cpp
  src/simulation.cpp
  src/trace.cpp
  src/world.cpp
)
add_library(ks::sim_core ALIAS ks_sim_core)
target_include_directories(ks_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE src)
target_compile_features(ks_sim_core PUBLIC cxx_std_20)
target_link_libraries(ks_sim_core PUBLIC ks::nav ks::student_build PRIVATE box2d::box2d Eigen3::Eigen)
target_compile_definitions(ks_sim_core PRIVATE KS_SOURCE_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources")
ks_set_warnings(ks_sim_core)
