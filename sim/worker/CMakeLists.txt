# ks-sim-worker: the process student code runs in (built next to kobuki-studio in <build>/bin).
add_executable(ks-sim-worker worker_main.cpp worker_driver.cpp)
target_include_directories(ks-sim-worker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/sim/src/isolation)
target_link_libraries(ks-sim-worker PRIVATE ks::sim ${CMAKE_DL_LIBS})
set_target_properties(ks-sim-worker PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
ks_set_warnings(ks-sim-worker)
