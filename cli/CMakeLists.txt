# The mpctune program: argv, files, the text, JSON and CSV reports, figures, and exit codes.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)

add_executable(mpctune_cli main.cpp output.cpp plot.cpp report.cpp)
set_target_properties(mpctune_cli PROPERTIES OUTPUT_NAME mpctune EXPORT_NAME mpctune)
target_link_libraries(mpctune_cli PRIVATE mpctune::study nlohmann_json::nlohmann_json CLI11::CLI11 fmt::fmt
                      mpctune_module_loader)
target_include_directories(mpctune_cli PRIVATE ${PROJECT_SOURCE_DIR}/plot)  # plot_abi.h
target_compile_definitions(mpctune_cli PRIVATE MPCTUNE_PLOT_MODULE_NAME="$<TARGET_FILE_NAME:mpctune_plot>")
add_dependencies(mpctune_cli mpctune_plot)
