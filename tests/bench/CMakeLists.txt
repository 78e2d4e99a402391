# tests/bench: benchmark targets that print figures (never pass/fail timing), one sub-folder per module.
file(GLOB ks_bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(sub ${ks_bench_dirs})
  if(IS_DIRECTORY ${sub} AND EXISTS ${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
