# The Python module `mpctune` (pybind11, Debian's pybind11-dev) over the library layers, for
# Debian's python3. Without pybind11 the build goes on without the module.
# Not in a sanitizer build: an instrumented module cannot be loaded into Debian's python3 (the
# sanitizer runtime would have to come first); the libraries under it are tested there anyway.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  message(STATUS "a sanitizer build: no Python module")
  return()
endif()
if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for (Debian's)")
endif()
find_package(pybind11 CONFIG)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found: no Python module (make deps installs pybind11-dev)")
  return()
endif()
pybind11_add_module(mpctune_python mpctune_module.cpp)
set_target_properties(mpctune_python PROPERTIES OUTPUT_NAME mpctune LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(mpctune_python PRIVATE mpctune_report)
# Where Debian's python3 looks for modules of the prefix /usr: lib/python3/dist-packages.
set(MPCTUNE_PYTHON_DIR lib/python3/dist-packages CACHE STRING "where the Python module is installed, under the prefix")
install(TARGETS mpctune_python LIBRARY DESTINATION ${MPCTUNE_PYTHON_DIR})
set(MPCTUNE_PYTHON_MODULE_DIR ${CMAKE_BINARY_DIR}/python PARENT_SCOPE)
