# libFuzzer targets (configure with -DREVOLVEC_FUZZ=ON and clang-16; see
# scripts/fuzz.sh). Everything in this configuration is compiled with the
# fuzzer's coverage instrumentation and address + undefined sanitizers.
add_executable(fuzz_check fuzz_check.cpp)
target_link_libraries(fuzz_check PRIVATE rv_compiler rv_envs rv_runtime)
target_link_options(fuzz_check PRIVATE -fsanitize=fuzzer)
