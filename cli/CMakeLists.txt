find_package(yaml-cpp CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)

configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.hpp @ONLY)

# Everything of the command line but main(): the program and the fuzz harness (fuzz/) link it.
add_library(mpctune_app STATIC
  closed_loop.cpp
  config.cpp
  header.cpp
  output.cpp
  pipeline.cpp
  plot.cpp
  report.cpp
  yaml_reader.cpp)
target_include_directories(mpctune_app PUBLIC ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mpctune_app PUBLIC mpctune::tuner yaml-cpp nlohmann_json::nlohmann_json)

add_executable(mpctune_cli main.cpp)
set_target_properties(mpctune_cli PROPERTIES OUTPUT_NAME mpctune)
target_link_libraries(mpctune_cli PRIVATE mpctune_app CLI11::CLI11)
include(GNUInstallDirs)
target_compile_definitions(mpctune_app PRIVATE
  MPCTUNE_PLOT_MODULE_NAME="$<TARGET_FILE_NAME:mpctune_plot>"
  MPCTUNE_MODULE_BUILD_DIR="${CMAKE_BINARY_DIR}/lib"
  MPCTUNE_MODULE_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/mpctune")

# PLplot lives in a module of its own, loaded when a figure is asked for (plot.cpp).
add_library(mpctune_plot MODULE plot_module.cpp)
target_include_directories(mpctune_plot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mpctune_plot PRIVATE mpctune::tuner yaml-cpp PkgConfig::PLPLOT)
set_target_properties(mpctune_plot PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
  CXX_VISIBILITY_PRESET hidden)
add_dependencies(mpctune_cli mpctune_plot)
