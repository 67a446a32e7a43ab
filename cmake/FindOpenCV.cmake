# FindOpenCV: OpenCV's own CMake package config where it is installed (Debian: libopencv-dev);
# otherwise the headers and libraries of the requested modules, found directly. Debian's
# per-module packages (libopencv-calib3d-dev, libopencv-imgproc-dev, ...) ship no CMake config.
# Result: OpenCV_FOUND, OpenCV_VERSION, OpenCV_INCLUDE_DIRS and OpenCV_LIBS (imported targets
# opencv_<module>, as OpenCV's own config names them).
set(_videt_opencv_components ${OpenCV_FIND_COMPONENTS})
set(_videt_opencv_required ${OpenCV_FIND_REQUIRED})
set(_videt_opencv_quietly ${OpenCV_FIND_QUIETLY})

find_package(OpenCV CONFIG QUIET COMPONENTS ${_videt_opencv_components})

# The nested call above overwrote the OpenCV_FIND_* variables of this call.
set(OpenCV_FIND_COMPONENTS ${_videt_opencv_components})
set(OpenCV_FIND_REQUIRED ${_videt_opencv_required})
set(OpenCV_FIND_QUIETLY ${_videt_opencv_quietly})

if(NOT OpenCV_FOUND)
  find_path(OpenCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
  if(OpenCV_INCLUDE_DIR AND EXISTS "${OpenCV_INCLUDE_DIR}/opencv2/core/version.hpp")
    file(STRINGS "${OpenCV_INCLUDE_DIR}/opencv2/core/version.hpp" _videt_opencv_version_lines
         REGEX "#define CV_VERSION_(MAJOR|MINOR|REVISION)[ \t]+[0-9]+")
    foreach(part MAJOR MINOR REVISION)
      string(REGEX REPLACE ".*#define CV_VERSION_${part}[ \t]+([0-9]+).*" "\\1" _videt_opencv_${part}
             "${_videt_opencv_version_lines}")
    endforeach()
    set(OpenCV_VERSION "${_videt_opencv_MAJOR}.${_videt_opencv_MINOR}.${_videt_opencv_REVISION}")
  endif()
  set(OpenCV_LIBS "")
  foreach(module IN LISTS _videt_opencv_components)
    find_library(OpenCV_${module}_LIBRARY opencv_${module})
    if(OpenCV_INCLUDE_DIR AND OpenCV_${module}_LIBRARY)
      set(OpenCV_${module}_FOUND TRUE)
      if(NOT TARGET opencv_${module})
        add_library(opencv_${module} UNKNOWN IMPORTED)
        set_target_properties(opencv_${module} PROPERTIES
          IMPORTED_LOCATION "${OpenCV_${module}_LIBRARY}"
          INTERFACE_INCLUDE_DIRECTORIES "${OpenCV_INCLUDE_DIR}")
      endif()
      list(APPEND OpenCV_LIBS opencv_${module})
    else()
      set(OpenCV_${module}_FOUND FALSE)
    endif()
  endforeach()
  set(OpenCV_INCLUDE_DIRS "${OpenCV_INCLUDE_DIR}")
  include(FindPackageHandleStandardArgs)
  find_package_handle_standard_args(OpenCV
    REQUIRED_VARS OpenCV_INCLUDE_DIR
    VERSION_VAR OpenCV_VERSION
    HANDLE_COMPONENTS)
endif()
