# tests/bench/app: `cmake --build build/dev --target bench_app_gui` prints the IDE's start time, fps and CPU.
if(NOT KS_BUILD_GUI)
  return()
endif()
add_custom_target(bench_app_gui
  COMMAND ${CMAKE_COMMAND} -E env KS_RESOURCES_DIR=${PROJECT_SOURCE_DIR}/resources
          bash ${CMAKE_CURRENT_SOURCE_DIR}/gui_bench.sh $<TARGET_FILE:kobuki-studio> 10
  DEPENDS kobuki-studio
  USES_TERMINAL
  COMMENT "Measuring the IDE (cold start, fps at x1, CPU)")
