# The libFuzzer target (clang only; `make fuzz` configures build-fuzz with it).
add_executable(scenario_fuzzer scenario_fuzzer.cpp fuzz_input.cpp)
target_link_libraries(scenario_fuzzer PRIVATE tethys::tethys tethys_run_io)
target_compile_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer)
