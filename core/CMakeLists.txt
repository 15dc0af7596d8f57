add_library(mpctune_core
  src/ackermann.cpp
  src/design.cpp
  src/error.cpp
  src/metrics.cpp
  src/mpc.cpp
  src/plant.cpp
  src/poles.cpp
  src/shift.cpp
  src/simulation.cpp)
add_library(mpctune::core ALIAS mpctune_core)
target_include_directories(mpctune_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(mpctune_core PUBLIC Eigen3::Eigen)
target_compile_features(mpctune_core PUBLIC cxx_std_17)
set_target_properties(mpctune_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
