# sim/debug: ks::sim_debug - the debugger (issue 7): the condition expression language,
# breakpoints, the state probe, recording and the timeline, why-not, and the pieces that drive
# the isolated worker (isolated replay, --break on a worker, gdb/MI source breakpoints).
add_library(ks_sim_debug STATIC
  src/break_run.cpp
  src/breakpoints.cpp
  src/expr.cpp
  src/gdb_mi.cpp
  src/isolated_replay.cpp
  src/mi_parser.cpp
  src/recording.cpp
  src/recording_sim.cpp
  src/session.cpp
  src/c_source_probe.cpp
  src/controller_module.cpp
  src/elf_symbols.cpp
  src/state_probe.cpp
  src/timeline.cpp
  src/why_not.cpp
  src/worker_source.cpp
)
add_library(ks::sim_debug ALIAS ks_sim_debug)
target_include_directories(ks_sim_debug PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE src)
target_link_libraries(ks_sim_debug PUBLIC ks::sim_core ks::sim_isolation
                      PRIVATE ks::student_build ${CMAKE_DL_LIBS})
ks_set_warnings(ks_sim_debug)
