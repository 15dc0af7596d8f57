# A C++ program on the installed mpctune libraries: it runs studies in-process, with no
# mpctune process and no files but the config it reads.
#   cmake -S examples/study -B build/study -DCMAKE_PREFIX_PATH=<mpctune prefix> && cmake --build build/study
#   build/study/study_example examples/hdct_1to3_upshift.yaml
cmake_minimum_required(VERSION 3.25)
project(mpctune_study_example LANGUAGES CXX)

find_package(mpctune 0.1 CONFIG REQUIRED)
add_executable(study_example study_example.cpp)
target_link_libraries(study_example PRIVATE mpctune::study)
target_compile_options(study_example PRIVATE -Wall -Wextra -Wpedantic -Werror)
