# ks-sim-worker: the process student code runs in (built next to kobuki-studio in <build>/bin).
# The worker confines itself before the controller runs (sim/isolation/src/sandbox.h): Landlock
# through raw system calls, the system-call allow-list through libseccomp (Debian libseccomp-dev),
# which compiles the rules to BPF for the running architecture.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SECCOMP REQUIRED IMPORTED_TARGET libseccomp)
add_executable(ks-sim-worker worker_main.cpp worker_driver.cpp
               ${PROJECT_SOURCE_DIR}/sim/isolation/src/sandbox_linux.cpp)
target_include_directories(ks-sim-worker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/sim/isolation/src)
target_link_libraries(ks-sim-worker PRIVATE ks::sim_core ks::sim_isolation ks::sim_debug PkgConfig::SECCOMP ${CMAKE_DL_LIBS})
set_target_properties(ks-sim-worker PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# The sandbox's system/popen/posix_spawn(p) must be what a controller module binds to.
target_link_options(ks-sim-worker PRIVATE
  "LINKER:--export-dynamic-symbol=system,--export-dynamic-symbol=popen"
  "LINKER:--export-dynamic-symbol=posix_spawn,--export-dynamic-symbol=posix_spawnp")
ks_set_warnings(ks-sim-worker)
