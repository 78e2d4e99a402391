# sim/src/isolation: compile student controllers and run them in ks-sim-worker (part of ks_sim).
target_sources(ks_sim PRIVATE
  controller_build.cpp
  isolated_run.cpp
  worker_process_posix.cpp
)
target_compile_definitions(ks_sim PRIVATE
  KS_BUILD_WORKER_PATH="${PROJECT_BINARY_DIR}/bin/ks-sim-worker"
  KS_SOURCE_NAV_DIR="${PROJECT_SOURCE_DIR}/nav")
