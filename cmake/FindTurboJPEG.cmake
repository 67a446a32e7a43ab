# FindTurboJPEG: the TurboJPEG API of libjpeg-turbo (Debian: libturbojpeg0-dev), which the core
# library decodes JPEG with. Found from its pkg-config file (libturbojpeg.pc) where there is one,
# else by header and library name. libjpeg-turbo's own CMake config is not used: it also checks
# for libjpeg's files (libjpeg62-turbo-dev), which a TurboJPEG build does not need.
# Result: TurboJPEG_FOUND, TurboJPEG_VERSION (from pkg-config, else empty), TurboJPEG_INCLUDE_DIR,
# TurboJPEG_LIBRARY and the imported target TurboJPEG::TurboJPEG.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(PC_TurboJPEG QUIET libturbojpeg)
endif()
find_path(TurboJPEG_INCLUDE_DIR turbojpeg.h HINTS ${PC_TurboJPEG_INCLUDEDIR} ${PC_TurboJPEG_INCLUDE_DIRS})
find_library(TurboJPEG_LIBRARY NAMES turbojpeg HINTS ${PC_TurboJPEG_LIBDIR} ${PC_TurboJPEG_LIBRARY_DIRS})
set(TurboJPEG_VERSION "${PC_TurboJPEG_VERSION}")

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(TurboJPEG REQUIRED_VARS TurboJPEG_LIBRARY TurboJPEG_INCLUDE_DIR
                                  VERSION_VAR TurboJPEG_VERSION)
if(TurboJPEG_FOUND AND NOT TARGET TurboJPEG::TurboJPEG)
  add_library(TurboJPEG::TurboJPEG UNKNOWN IMPORTED)
  set_target_properties(TurboJPEG::TurboJPEG PROPERTIES
    IMPORTED_LOCATION "${TurboJPEG_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${TurboJPEG_INCLUDE_DIR}")
endif()
mark_as_advanced(TurboJPEG_INCLUDE_DIR TurboJPEG_LIBRARY)
