# The libFuzzer harness (clang only): configure with the fuzz preset (make fuzz, make test).
add_executable(mpctune_fuzz_config fuzz_config.cpp)
target_link_libraries(mpctune_fuzz_config PRIVATE mpctune::study)
target_link_options(mpctune_fuzz_config PRIVATE -fsanitize=fuzzer)

# The replay of make test: every committed input once (-runs=0), the examples, the bad-config
# corpus and the regression inputs of past findings. -timeout turns a hang (the yaml-cpp loops
# and the old 14 s horizon search, 40 times slower under the sanitizers) into a failure.
add_test(NAME fuzz.replay
         COMMAND mpctune_fuzz_config -runs=0 -timeout=120 -dict=${CMAKE_CURRENT_SOURCE_DIR}/config.dict
                 ${CMAKE_CURRENT_SOURCE_DIR}/regressions ${PROJECT_SOURCE_DIR}/examples
                 ${PROJECT_SOURCE_DIR}/tests/bad_configs)
