cmake_minimum_required(VERSION 3.25)
project(mpctune VERSION 0.1.0 DESCRIPTION "From a gear-shift speed spec to verified MPC gains"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(core)
add_subdirectory(tuner)
add_subdirectory(cli)

option(MPCTUNE_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)

if(PROJECT_IS_TOP_LEVEL)
  if(MPCTUNE_BUILD_BENCHMARKS)
    add_subdirectory(bench)
  endif()
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
endif()
