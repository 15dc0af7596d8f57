# A stand-alone consumer of an installed mpctune: the header is generated at build time from
# the shift's config, and a small program runs the reference runtime against a shaft model.
#   cmake -S examples/ecu -B build/ecu -DCMAKE_PREFIX_PATH=<mpctune prefix> && cmake --build build/ecu
cmake_minimum_required(VERSION 3.25)
project(mpctune_ecu_example LANGUAGES C)

find_package(mpctune 0.1 CONFIG REQUIRED)
set(SHIFT_CONFIG "${CMAKE_CURRENT_SOURCE_DIR}/../hdct_1to3_upshift.yaml" CACHE FILEPATH
    "the mpctune config of the shift")

add_executable(ecu_demo ecu_demo.c)
target_link_libraries(ecu_demo PRIVATE mpctune::runtime)
target_compile_options(ecu_demo PRIVATE -std=c99 -Wall -Wextra -Wpedantic -Werror -Wconversion)
mpctune_add_gain_header(ecu_demo CONFIG "${SHIFT_CONFIG}" OUTPUT gains/hdct_sync_gains.h)
target_link_libraries(ecu_demo PRIVATE m)
