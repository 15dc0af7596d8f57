# The mpctune program: argv, files, the text, JSON and CSV reports, figures, and exit codes.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)

add_executable(mpctune_cli main.cpp output.cpp plot.cpp report.cpp)
set_target_properties(mpctune_cli PROPERTIES OUTPUT_NAME mpctune EXPORT_NAME mpctune)
target_link_libraries(mpctune_cli PRIVATE mpctune::study nlohmann_json::nlohmann_json CLI11::CLI11 fmt::fmt)
target_compile_definitions(mpctune_cli PRIVATE
  MPCTUNE_PLOT_MODULE_NAME="$<TARGET_FILE_NAME:mpctune_plot>"
  MPCTUNE_MODULE_BUILD_DIR="${CMAKE_BINARY_DIR}/lib"
  MPCTUNE_MODULE_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/mpctune")
add_dependencies(mpctune_cli mpctune_plot)
