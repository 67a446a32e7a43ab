# The Python module `videt` (docs/python.md): the extension `_videt`, built with pybind11 from
# Debian's pybind11-dev, in the package folder build/python/videt/ with __init__.py, the type stub
# and py.typed, so that PYTHONPATH=build/python imports it; `cmake --install` puts the package in
# VIDET_PYTHON_INSTALL_DIR under the prefix.
if(NOT VIDET_PYTHON MATCHES "^(AUTO|ON|OFF)$")
  message(FATAL_ERROR "VIDET_PYTHON=${VIDET_PYTHON}: give AUTO, ON or OFF")
endif()
set(VIDET_HAVE_PYTHON OFF PARENT_SCOPE)
if(VIDET_PYTHON STREQUAL "OFF")
  return()
endif()
if(VIDET_SANITIZE OR VIDET_FUZZ OR CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  message(STATUS "videt: Python module: OFF (not with the sanitizers: python3 cannot load such a module)")
  return()
endif()

# Debian's interpreter, whose NumPy (python3-numpy) and dist-packages the module is for, unless
# -DPython3_EXECUTABLE names another (a pyenv or virtualenv python3 first on PATH has no NumPy).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python 3 interpreter the module is built for")
endif()
if(VIDET_PYTHON STREQUAL "ON")
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
else()
  find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(STATUS "videt: Python module: OFF (needs python3-dev and pybind11-dev)")
    return()
  endif()
endif()
message(STATUS "videt: Python module: ON (${Python3_EXECUTABLE}, Python ${Python3_VERSION})")

# Debian's layout: packages of the prefix /usr in lib/python3/dist-packages; under any other
# prefix (the default /usr/local, /opt/...) in lib/python3.X/dist-packages, where Debian's python3
# looks under /usr/local.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(videt_python_dir_default lib/python3/dist-packages)
else()
  set(videt_python_dir_default lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(VIDET_PYTHON_INSTALL_DIR "${videt_python_dir_default}" CACHE STRING
    "Where cmake --install puts the Python package videt, relative to the prefix")

pybind11_add_module(videt_python MODULE NO_EXTRAS
  src/module.cpp src/errors.cpp src/images.cpp src/stereo.cpp src/calibration.cpp src/relief.cpp
  src/haptics.cpp src/eval.cpp src/pipeline.cpp
  ${PROJECT_SOURCE_DIR}/apps/parameter_flags.cpp)
set(package_dir ${PROJECT_BINARY_DIR}/python/videt)
set_target_properties(videt_python PROPERTIES OUTPUT_NAME _videt LIBRARY_OUTPUT_DIRECTORY ${package_dir}
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(videt_python PRIVATE ${PROJECT_SOURCE_DIR}/apps ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(videt_python PRIVATE videt nlohmann_json::nlohmann_json)

# The package's Python files beside the extension, copied on every build that changes them.
set(package_files videt/__init__.py videt/_videt.pyi videt/py.typed)
set(copied)
foreach(file ${package_files})
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/python/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${file} ${PROJECT_BINARY_DIR}/python/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  list(APPEND copied ${PROJECT_BINARY_DIR}/python/${file})
endforeach()
add_custom_target(videt_python_package ALL DEPENDS ${copied})
add_dependencies(videt_python videt_python_package)

install(TARGETS videt_python LIBRARY DESTINATION ${VIDET_PYTHON_INSTALL_DIR}/videt COMPONENT python)
list(TRANSFORM package_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
install(FILES ${package_files} DESTINATION ${VIDET_PYTHON_INSTALL_DIR}/videt COMPONENT python)
set(VIDET_HAVE_PYTHON ON PARENT_SCOPE)
