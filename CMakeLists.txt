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

# Installed package: the mpctune program with its modules, the reference runtime's sources,
# and a CMake package config with mpctune_add_gain_header() (docs/header.md).
include(GNUInstallDirs)
install(TARGETS mpctune_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS mpctune_ipopt mpctune_plot LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/mpctune)
install(FILES examples/ecu/mpctune_runtime.h examples/ecu/mpctune_runtime.c
        DESTINATION ${CMAKE_INSTALL_DATADIR}/mpctune/runtime)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/mpctuneConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/mpctuneConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mpctune
  PATH_VARS CMAKE_INSTALL_BINDIR CMAKE_INSTALL_DATADIR)
# A host program and C sources: usable by any target architecture (a 32-bit ECU, say).
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mpctuneConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mpctuneConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/mpctuneConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mpctune)

option(MPCTUNE_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)
option(MPCTUNE_BUILD_FUZZERS "Build the libFuzzer harness in fuzz/ (clang; the fuzz preset)" OFF)

if(PROJECT_IS_TOP_LEVEL)
  if(MPCTUNE_BUILD_BENCHMARKS)
    add_subdirectory(bench)
  endif()
  if(MPCTUNE_BUILD_FUZZERS)
    enable_testing()
    add_subdirectory(fuzz)
  endif()
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
endif()
