# sim/virtual_kobuki: ks::virtual_kobuki - the simulated Kobuki on a pty (hardware in the loop for
# kobuki-robot and deploy). Builds on the simulation only.
add_library(ks_virtual_kobuki STATIC src/virtual_kobuki.cpp src/pty_link_posix.cpp)
add_library(ks::virtual_kobuki ALIAS ks_virtual_kobuki)
target_include_directories(ks_virtual_kobuki PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE src)
target_link_libraries(ks_virtual_kobuki PUBLIC ks::sim_core ks::nav)
ks_set_warnings(ks_virtual_kobuki)
