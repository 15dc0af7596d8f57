find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(NLopt CONFIG REQUIRED)
include(GNUInstallDirs)

# The loader of the optional modules (private/module.hpp), shared by the tuner and the program
# and never installed: its header, the folders it searches, libdl.
add_library(mpctune_module_loader INTERFACE)
target_include_directories(mpctune_module_loader INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/private)
target_compile_definitions(mpctune_module_loader INTERFACE
  MPCTUNE_MODULE_BUILD_DIR="${CMAKE_BINARY_DIR}/lib"
  MPCTUNE_MODULE_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/mpctune"
  MPCTUNE_MODULE_DIR_FROM_BIN="../${CMAKE_INSTALL_LIBDIR}/mpctune")
target_link_libraries(mpctune_module_loader INTERFACE ${CMAKE_DL_LIBS})

# Ipopt lives in a module of its own, loaded on first use: linking it (with MUMPS, BLAS and
# their start-up) into every mpctune process would cost about 10 ms per run. Its C ABI is
# src/ipopt_abi.h.
add_library(mpctune_ipopt MODULE src/ipopt_module.cpp)
target_link_libraries(mpctune_ipopt PRIVATE PkgConfig::IPOPT)
set_target_properties(mpctune_ipopt PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
  CXX_VISIBILITY_PRESET hidden)

# mpctune::tuner: the weights Q and R that reproduce a design's gain.
add_library(mpctune_tuner STATIC
  src/ipopt_backend.cpp
  src/centre.cpp
  src/placement.cpp
  src/nlopt_backend.cpp
  src/tuner.cpp)
add_library(mpctune::tuner ALIAS mpctune_tuner)
target_include_directories(mpctune_tuner
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mpctune_tuner PUBLIC mpctune::core ${CMAKE_DL_LIBS}
                      PRIVATE NLopt::nlopt $<BUILD_INTERFACE:mpctune_module_loader>)
target_compile_definitions(mpctune_tuner PRIVATE MPCTUNE_IPOPT_MODULE_NAME="$<TARGET_FILE_NAME:mpctune_ipopt>")
add_dependencies(mpctune_tuner mpctune_ipopt)
set_target_properties(mpctune_tuner PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME tuner)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS mpctune_ipopt LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/mpctune)
