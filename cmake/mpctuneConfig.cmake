# mpctune package: find_package(mpctune CONFIG) gives
#   mpctune::mpctune                       the mpctune program (imported executable)
#   MPCTUNE_RUNTIME_SOURCES                the reference runtime controller (C99 sources)
#   MPCTUNE_RUNTIME_INCLUDE_DIR            its header's folder
#   mpctune_add_gain_header(<target> CONFIG <file.yaml> [OUTPUT <header>])
#       regenerates the gain header at build time whenever the config changes (with
#       `mpctune tune CONFIG --header OUTPUT`, which writes it only when the design passes),
#       adds it to <target>'s sources and its folder to <target>'s include path.
#       OUTPUT defaults to ${CMAKE_CURRENT_BINARY_DIR}/mpctune/<config name>_gains.h.
get_filename_component(_mpctune_prefix "${CMAKE_CURRENT_LIST_DIR}/../../.." ABSOLUTE)

if(NOT TARGET mpctune::mpctune)
  add_executable(mpctune::mpctune IMPORTED)
  set_target_properties(mpctune::mpctune PROPERTIES IMPORTED_LOCATION "${_mpctune_prefix}/bin/mpctune")
endif()
set(MPCTUNE_RUNTIME_INCLUDE_DIR "${_mpctune_prefix}/share/mpctune/runtime")
set(MPCTUNE_RUNTIME_SOURCES "${MPCTUNE_RUNTIME_INCLUDE_DIR}/mpctune_runtime.c")

function(mpctune_add_gain_header target)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "CONFIG;OUTPUT" "")
  if(NOT ARG_CONFIG)
    message(FATAL_ERROR "mpctune_add_gain_header(${target} ...): CONFIG <file.yaml> is required")
  endif()
  get_filename_component(config "${ARG_CONFIG}" ABSOLUTE)
  if(NOT ARG_OUTPUT)
    get_filename_component(stem "${config}" NAME_WE)
    set(ARG_OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/mpctune/${stem}_gains.h")
  endif()
  get_filename_component(output "${ARG_OUTPUT}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  get_filename_component(folder "${output}" DIRECTORY)
  add_custom_command(
    OUTPUT "${output}"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${folder}"
    COMMAND mpctune::mpctune tune "${config}" --header "${output}"
    DEPENDS "${config}" mpctune::mpctune
    COMMENT "mpctune: gain header ${output} from ${config}"
    VERBATIM)
  target_sources(${target} PRIVATE "${output}")
  target_include_directories(${target} PRIVATE "${folder}")
endfunction()
