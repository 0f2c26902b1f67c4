# libFuzzer targets (configure with -DCMAKE_CXX_COMPILER=clang++ -DSMCTUNE_FUZZ=ON; .ci/fuzz).
add_executable(smctune_fuzz_json fuzz_json_loaders.cpp)
target_link_libraries(smctune_fuzz_json PRIVATE smctune::results)
target_link_options(smctune_fuzz_json PRIVATE -fsanitize=fuzzer)
