# mpctune::runtime: the reference C99 controller, given as its source so that every consumer
# compiles it for its own target (a 32-bit ECU, say) and scalar (float, or double with
# MPCTUNE_RT_DOUBLE defined).
add_library(mpctune_runtime INTERFACE)
add_library(mpctune::runtime ALIAS mpctune_runtime)
target_sources(mpctune_runtime INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/mpctune_runtime.c>
  $<INSTALL_INTERFACE:$<INSTALL_PREFIX>/${CMAKE_INSTALL_DATADIR}/mpctune/runtime/mpctune_runtime.c>)
target_include_directories(mpctune_runtime INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_DATADIR}/mpctune/runtime>)
set_target_properties(mpctune_runtime PROPERTIES EXPORT_NAME runtime)
install(FILES mpctune_runtime.h mpctune_runtime.c DESTINATION ${CMAKE_INSTALL_DATADIR}/mpctune/runtime)
