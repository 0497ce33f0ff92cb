# libFuzzer target: scenario text -> loader and validator -> controllers -> a very short run.
# Configure with clang and -DCOXSWAIN_BUILD_FUZZ=ON -DCOXSWAIN_SANITIZE=address,undefined;
# tools/ci-hardening.sh does, and runs it for a bounded time seeded with scenarios/paper/*.yaml.
add_executable(fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE coxswain coxswain_warnings)
target_compile_options(fuzz_scenario PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer)
