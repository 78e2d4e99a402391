# tests/bench/deploy: one-click deploy on loopback (connect, login, pre-flight, upload, start), printed.
# Usage: ks_bench_deploy [RUNS] [ARM_KOBUKI_ROBOT]  (with the ARM build: qemu + virtual Kobuki)
add_executable(ks_bench_deploy bench_deploy.cpp)
target_link_libraries(ks_bench_deploy PRIVATE ks::deploy ks::virtual_kobuki ks_test_sshd)
target_include_directories(ks_bench_deploy PRIVATE ${PROJECT_SOURCE_DIR}/tests/deploy)
target_compile_definitions(ks_bench_deploy PRIVATE KS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ks_set_warnings(ks_bench_deploy)
