# tests/fuzz/nav: libFuzzer target for the Kobuki frame decoder; a 10 s ctest run on the seed corpus.
# The codec is compiled into the target (not linked from ks_nav) so libFuzzer sees its coverage.
add_executable(fuzz_nav_decoder fuzz_decoder.c ${PROJECT_SOURCE_DIR}/nav/src/codec.c)
target_include_directories(fuzz_nav_decoder PRIVATE $<TARGET_PROPERTY:ks_nav,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_options(fuzz_nav_decoder PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_nav_decoder PRIVATE -fsanitize=fuzzer,address,undefined)
ks_set_warnings(fuzz_nav_decoder)
# New inputs go to a scratch folder in the build tree; the committed seeds are only read.
set(ks_fuzz_work ${CMAKE_CURRENT_BINARY_DIR}/corpus_work)
file(MAKE_DIRECTORY ${ks_fuzz_work})
add_test(NAME nav_fuzz_decoder
         COMMAND fuzz_nav_decoder -max_total_time=10 -timeout=5 ${ks_fuzz_work}
                 ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
