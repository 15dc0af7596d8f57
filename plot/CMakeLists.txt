# The plotter: PLplot lives in a module of its own, loaded by the program when a figure is
# asked for (cli/plot.cpp), so that PLplot's start-up costs nothing to runs without a figure.
# Its C ABI is plot_abi.h; it needs none of mpctune's C++ types.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
add_library(mpctune_plot MODULE plot_module.cpp)
target_link_libraries(mpctune_plot PRIVATE PkgConfig::PLPLOT)
set_target_properties(mpctune_plot PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
  CXX_VISIBILITY_PRESET hidden)
install(TARGETS mpctune_plot LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/mpctune)
