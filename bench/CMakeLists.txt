find_package(benchmark CONFIG REQUIRED)
add_executable(mpctune_bench tuner_bench.cpp)
target_link_libraries(mpctune_bench PRIVATE mpctune::study benchmark::benchmark)
