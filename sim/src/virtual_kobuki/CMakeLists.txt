# virtual_kobuki: the simulated Kobuki on a pty (hardware in the loop for kobuki-robot and deploy).
add_library(ks_virtual_kobuki STATIC virtual_kobuki.cpp pty_link_posix.cpp)
add_library(ks::virtual_kobuki ALIAS ks_virtual_kobuki)
target_include_directories(ks_virtual_kobuki PUBLIC ${PROJECT_SOURCE_DIR}/sim/include)
target_link_libraries(ks_virtual_kobuki PUBLIC ks::sim ks::nav)
ks_set_warnings(ks_virtual_kobuki)
