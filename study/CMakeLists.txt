# mpctune::study: design, tune, verify and simulate a config, with the verdict. No argv, no
# files, no printing, no exit codes.
find_package(Threads REQUIRED)
#
# The MPC of the simulation is the runtime the ECU compiles (mpctune::runtime), built here once
# per scalar: each copy of runtime/mpctune_runtime.c, with the C++ half that drives it
# (src/runtime_mpc.cpp), has its functions renamed, so that both live in one program.
foreach(scalar float double)
  set(lib mpctune_study_runtime_${scalar})
  add_library(${lib} OBJECT src/runtime_mpc.cpp)
  target_link_libraries(${lib} PRIVATE mpctune::runtime mpctune::codegen mpctune::core)
  target_compile_definitions(${lib} PRIVATE mpctune_start=mpctune_${scalar}_start
                             mpctune_step=mpctune_${scalar}_step
                             mpctune_load=mpctune_${scalar}_load mpctune_select=mpctune_${scalar}_select
                             $<$<STREQUAL:${scalar},double>:MPCTUNE_RT_DOUBLE>)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()

add_library(mpctune_study STATIC src/closed_loop.cpp src/parallel.cpp src/robustness.cpp src/study.cpp src/sweep.cpp
  $<TARGET_OBJECTS:mpctune_study_runtime_float> $<TARGET_OBJECTS:mpctune_study_runtime_double>)
add_library(mpctune::study ALIAS mpctune_study)
target_include_directories(mpctune_study PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mpctune_study PUBLIC mpctune::config mpctune::codegen mpctune::tuner mpctune::core Threads::Threads)
set_target_properties(mpctune_study PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME study)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
