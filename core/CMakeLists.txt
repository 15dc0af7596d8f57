# mpctune::core: plant models, discretization, poles, Ackermann, the MPC gain, simulation and
# step metrics. Eigen only.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/mpctune/core/version.hpp @ONLY)
add_library(mpctune_core STATIC
  src/ackermann.cpp
  src/closed_loop_rule.cpp
  src/design.cpp
  src/margins.cpp
  src/error.cpp
  src/metrics.cpp
  src/mpc.cpp
  src/plant.cpp
  src/poles.cpp
  src/shift.cpp
  src/simulation.cpp
  src/text.cpp)
add_library(mpctune::core ALIAS mpctune_core)
target_include_directories(mpctune_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mpctune_core PUBLIC Eigen3::Eigen)
target_compile_features(mpctune_core PUBLIC cxx_std_17)
set_target_properties(mpctune_core PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME core)
install(DIRECTORY include/ ${CMAKE_CURRENT_BINARY_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
