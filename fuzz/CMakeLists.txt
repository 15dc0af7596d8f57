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

# The readers of mpctune a2l, each with its own harness and seeds (fuzz/elf, fuzz/a2l): the ELF
# symbol table, and the A2L grammar against a program linked with a calibration source file
# (fuzz/elf/ecu.elf, built from examples/hdct_1to3_upshift.yaml as docs/fuzzing.md says).
add_executable(mpctune_fuzz_elf fuzz_elf.cpp)
target_link_libraries(mpctune_fuzz_elf PRIVATE mpctune_ecu_files)
target_link_options(mpctune_fuzz_elf PRIVATE -fsanitize=fuzzer)
add_executable(mpctune_fuzz_a2l fuzz_a2l.cpp)
target_link_libraries(mpctune_fuzz_a2l PRIVATE mpctune_ecu_files)
target_link_options(mpctune_fuzz_a2l PRIVATE -fsanitize=fuzzer)
add_test(NAME fuzz.replay_elf COMMAND mpctune_fuzz_elf -runs=0 -timeout=10 ${CMAKE_CURRENT_SOURCE_DIR}/elf)
add_test(NAME fuzz.replay_a2l COMMAND mpctune_fuzz_a2l -runs=0 -timeout=10 ${CMAKE_CURRENT_SOURCE_DIR}/a2l)
set_tests_properties(fuzz.replay_a2l PROPERTIES ENVIRONMENT "MPCTUNE_FUZZ_ELF=${CMAKE_CURRENT_SOURCE_DIR}/elf/ecu.elf")
