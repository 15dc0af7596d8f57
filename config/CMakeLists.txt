# mpctune::config: YAML text to a typed Config, every section checked, every key's line kept.
# yaml-cpp stays private to it.
find_package(yaml-cpp CONFIG REQUIRED)
add_library(mpctune_config STATIC src/config.cpp src/yaml_reader.cpp)
add_library(mpctune::config ALIAS mpctune_config)
target_include_directories(mpctune_config
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mpctune_config PUBLIC mpctune::tuner PRIVATE mpctune::codegen yaml-cpp)
set_target_properties(mpctune_config PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME config)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
