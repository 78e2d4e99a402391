# tests/sim: one sub-folder per part of ks::sim (several helpers add theirs), each with its own CMakeLists.
file(GLOB ks_sim_test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(sub ${ks_sim_test_dirs})
  if(IS_DIRECTORY ${sub} AND EXISTS ${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
