# sim/isolation: ks::sim_isolation - run student controllers (built by ks::student_build) in
# ks-sim-worker (sim/worker), over shared memory. The worker's own confinement (sandbox.h,
# sandbox_linux.cpp) and the shared-memory layout live here too; the worker compiles them in.
# Under KS_SANITIZE the worker is sanitized like everything else; student modules are built
# without sanitizers and load into it fine. The caller sets ASAN_OPTIONS for the worker so fault
# signals reach its own handlers (handle_segv=0, ...) and student leaks are not reported.
add_library(ks_sim_isolation STATIC
  src/isolated_run.cpp
  src/worker_process_posix.cpp
)
add_library(ks::sim_isolation ALIAS ks_sim_isolation)
target_include_directories(ks_sim_isolation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE src)
target_link_libraries(ks_sim_isolation PUBLIC ks::sim_core ks::student_build)
target_compile_definitions(ks_sim_isolation PRIVATE
  KS_BUILD_WORKER_PATH="${PROJECT_BINARY_DIR}/bin/ks-sim-worker")
ks_set_warnings(ks_sim_isolation)
