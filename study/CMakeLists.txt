# mpctune::study: design, tune, verify and simulate a config, with the verdict. No argv, no
# files, no printing, no exit codes.
find_package(Threads REQUIRED)
add_library(mpctune_study STATIC src/closed_loop.cpp src/study.cpp src/sweep.cpp)
add_library(mpctune::study ALIAS mpctune_study)
target_include_directories(mpctune_study PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mpctune_study PUBLIC mpctune::config mpctune::codegen mpctune::tuner mpctune::core Threads::Threads)
set_target_properties(mpctune_study PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME study)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
