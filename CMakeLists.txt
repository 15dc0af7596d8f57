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
# The compile commands, for clang-tidy (tests/lint/tidy.sh).
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
# The date of this version (2026-12-15), for generated pages that carry one (the man page).
set(MPCTUNE_VERSION_EPOCH 1797292800)

# The layers, each a library that depends only on the ones above it (docs/design.md §1):
add_subdirectory(core)     # mpctune::core     math, Eigen only
add_subdirectory(tuner)    # mpctune::tuner    weights Q and R (NLopt; Ipopt in a module)
add_subdirectory(codegen)  # mpctune::codegen  the gain header from a typed artifact
add_subdirectory(config)   # mpctune::config   YAML to a typed Config (yaml-cpp)
add_subdirectory(runtime)  # mpctune::runtime  the C99 controller the ECU runs
add_subdirectory(study)    # mpctune::study    design, tune, verify, simulate, verdict
add_subdirectory(plot)     # the plotter module (PLplot)
add_subdirectory(cli)      # the mpctune program
add_subdirectory(python)   # the Python module (pybind11)

# Installed package (docs/design.md §6): find_package(mpctune) gives the program, the runtime's
# sources and mpctune_add_gain_header() to every project, and to C++ projects the libraries.
install(TARGETS mpctune_cli EXPORT mpctuneProgramTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS mpctune_runtime EXPORT mpctuneProgramTargets)
install(EXPORT mpctuneProgramTargets NAMESPACE mpctune:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mpctune)
install(TARGETS mpctune_core mpctune_tuner mpctune_config mpctune_codegen mpctune_study
        EXPORT mpctuneLibraryTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT mpctuneLibraryTargets NAMESPACE mpctune:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mpctune)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/mpctuneConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/mpctuneConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mpctune)
# The program and the C sources serve any target architecture (a 32-bit ECU, say); the C++
# libraries are for host programs only and are loaded only by projects that enable C++.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mpctuneConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mpctuneConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/mpctuneConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mpctune)

# A Debian package of the installed tree (make package): the program, its modules, the
# libraries and headers, the runtime's sources, the CMake package, the Python module, the bash
# completion and the man page, under /usr. Its dependencies are named, not probed, so that the
# same sources give the same control file.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME mpctune)
set(CPACK_PACKAGE_VENDOR "mpctune")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "mpctune developers <mpctune@localhost>")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libc6, libstdc++6, libyaml-cpp0.7, libnlopt0, coinor-libipopt1v5, libplplot17, plplot-driver-cairo")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-numpy")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "cmake, python3-matplotlib")
set(CPACK_SOURCE_DATE_EPOCH ${MPCTUNE_VERSION_EPOCH})
include(CPack)

option(MPCTUNE_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)
option(MPCTUNE_LINT "clang-format and clang-tidy as tests (tests/lint/; the ci preset)" OFF)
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
