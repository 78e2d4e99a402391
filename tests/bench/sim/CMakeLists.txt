# tests/bench/sim: simulator speed (ticks/s, us/tick, x real time) with controllers linked in-process.
add_library(ks_bench_template OBJECT ${PROJECT_SOURCE_DIR}/resources/controllers/template.c)
target_compile_definitions(ks_bench_template PRIVATE KobukiNavigationStatechart=ks_template_bench)
target_link_libraries(ks_bench_template PRIVATE ks::nav)

add_executable(ks_bench_sim bench_sim.cpp $<TARGET_OBJECTS:ks_bench_template>)
target_link_libraries(ks_bench_sim PRIVATE ks::sim)
target_include_directories(ks_bench_sim PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)
target_compile_definitions(ks_bench_sim PRIVATE KS_SOURCE_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources")
ks_set_warnings(ks_bench_sim)
