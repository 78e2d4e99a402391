# tests/deploy: toolchains and robot build, the SSH layer and the deployer against a loopback sshd.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core)
add_library(ks_test_sshd STATIC loopback_sshd.cpp)
target_link_libraries(ks_test_sshd PUBLIC Qt6::Core)
ks_set_warnings(ks_test_sshd)

ks_add_gtest(ks_deploy_tests
  SOURCES ssh_test.cpp deployer_test.cpp toolchain_test.cpp
  LIBS ks::deploy ks_test_sshd)
