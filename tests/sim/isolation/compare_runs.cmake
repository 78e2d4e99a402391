# compare_runs.cmake - runs `kobuki-studio run A` and `run B` with the same options and checks that
# both complete with the same final pose and distance (a chart and the C it stands for must agree).
foreach(which A B)
  separate_arguments(opts UNIX_COMMAND "${OPTS}")
  execute_process(COMMAND ${EXE} run ${${which}} ${opts} RESULT_VARIABLE code
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "kobuki-studio run ${${which}} exited with ${code}:\n${out}${err}")
  endif()
  string(REGEX MATCH "final pose[^\n]*" pose_${which} "${out}")
  string(REGEX MATCH "distance[^\n]*" dist_${which} "${out}")
  if(NOT pose_${which})
    message(FATAL_ERROR "kobuki-studio run ${${which}} printed no final pose:\n${out}")
  endif()
endforeach()
if(NOT pose_A STREQUAL pose_B OR NOT dist_A STREQUAL dist_B)
  message(FATAL_ERROR "the two controllers drove differently:\n  ${A}: ${pose_A}, ${dist_A}\n  ${B}: ${pose_B}, ${dist_B}")
endif()
