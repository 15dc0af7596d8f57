find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(NLopt CONFIG REQUIRED)

add_library(mpctune_tuner
  src/ipopt_backend.cpp
  src/nlopt_backend.cpp
  src/tuner.cpp)
add_library(mpctune::tuner ALIAS mpctune_tuner)
target_include_directories(mpctune_tuner
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mpctune_tuner PUBLIC mpctune::core PRIVATE PkgConfig::IPOPT NLopt::nlopt)
