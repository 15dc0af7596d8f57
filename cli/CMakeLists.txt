find_package(yaml-cpp CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)

configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.hpp @ONLY)

add_executable(mpctune_cli
  main.cpp
  closed_loop.cpp
  config.cpp
  output.cpp
  plot.cpp
  report.cpp
  yaml_reader.cpp)
set_target_properties(mpctune_cli PROPERTIES OUTPUT_NAME mpctune)
target_include_directories(mpctune_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mpctune_cli PRIVATE mpctune::tuner yaml-cpp CLI11::CLI11 nlohmann_json::nlohmann_json
                      PkgConfig::PLPLOT)
