# tests/deploy: toolchains and robot build, the SSH layer and the deployer against a loopback sshd.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core)
# Shared with tests/app/deploy and tests/bench/deploy: the loopback sshd, loopback_target.h
# (DeployOptions for it) and hil_helpers.h (a virtual Kobuki on a thread; link ks::virtual_kobuki).
add_library(ks_test_sshd STATIC loopback_sshd.cpp)
target_include_directories(ks_test_sshd PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ks_test_sshd PUBLIC Qt6::Core ks::deploy)
ks_set_warnings(ks_test_sshd)

ks_add_gtest(ks_deploy_tests
  SOURCES ssh_test.cpp deployer_test.cpp deploy_job_test.cpp toolchain_test.cpp keyring_test.cpp
  LIBS ks::deploy ks_test_sshd)

# Hardware in the loop: the virtual Kobuki with the real kobuki-robot (host, and ARM under qemu
# deployed through the loopback sshd by the real kobuki-studio binary).
if(TARGET ks_virtual_kobuki AND TARGET kobuki-robot)
  ks_add_gtest(ks_deploy_hil_tests
    SOURCES virtual_kobuki_test.cpp deploy_hil_test.cpp robot_log_hil_test.cpp ${PROJECT_SOURCE_DIR}/resources/controllers/template.c
    LIBS ks::virtual_kobuki ks::sim ks::deploy ks_test_sshd)   # ks::sim: robot_log_hil_test (ks/sim/robot_log.h)
  target_compile_definitions(ks_deploy_hil_tests PRIVATE
    KS_HOST_ROBOT="$<TARGET_FILE:kobuki-robot>"
    KS_STUDIO="$<TARGET_FILE:kobuki-studio>")
  add_dependencies(ks_deploy_hil_tests kobuki-robot kobuki-studio)
endif()
