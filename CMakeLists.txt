cmake_minimum_required(VERSION 3.25)
project(videt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VIDET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VIDET_BUILD_TESTS "Build the tests" ON)
option(VIDET_BUILD_BENCH "Build the benchmarks" ON)
# ON (scripts/setup.sh, CI): a test whose outside tool (validator, reader, codec, ctags) is
# missing fails instead of skipping.
# ON (clang-14 only; scripts/fuzz.sh): the library is built for libFuzzer and fuzz/ makes one
# libFuzzer binary per loader. OFF: fuzz/ makes replay programs that CTest runs on the seeds.
option(VIDET_FUZZ "Build the fuzz targets for libFuzzer (clang)" OFF)
option(VIDET_REQUIRE_TEST_TOOLS "Tests fail, not skip, where an outside tool they need is missing" OFF)
set(VIDET_OPENCV "AUTO" CACHE STRING "Build the OpenCV adapter and the tools that need it: AUTO, ON or OFF")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

add_compile_options(-Wall -Wextra)
if(VIDET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(VIDET_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VIDET_FUZZ needs clang (libFuzzer): configure with CXX=clang++-14 (scripts/fuzz.sh does)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# LLVM's linker where the compiler can use it (Debian package lld, scripts/setup.sh): it links a
# test program in about a third of the time GNU ld takes (0.36 against 1.23 s for
# test_bad_inputs), and CI links about 80 of them in each of its three builds.
# VIDET_LINKER=default keeps the toolchain's own.
set(VIDET_LINKER "AUTO" CACHE STRING "Linker: AUTO (lld where it works), lld or default")
if(NOT VIDET_LINKER MATCHES "^(AUTO|lld|default)$")
  message(FATAL_ERROR "VIDET_LINKER=${VIDET_LINKER}: give AUTO, lld or default")
endif()
if(NOT VIDET_LINKER STREQUAL "default")
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=lld VIDET_HAVE_LLD)
  if(VIDET_HAVE_LLD)
    add_link_options(-fuse-ld=lld)
  elseif(VIDET_LINKER STREQUAL "lld")
    message(FATAL_ERROR "VIDET_LINKER=lld: ${CMAKE_CXX_COMPILER} cannot link with -fuse-ld=lld (Debian package lld)")
  endif()
endif()

find_package(PNG REQUIRED)
find_package(TurboJPEG REQUIRED)  # cmake/FindTurboJPEG.cmake (Debian libturbojpeg0-dev)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)

set(VIDET_HAVE_OPENCV OFF)
if(NOT VIDET_OPENCV STREQUAL "OFF")
  if(VIDET_OPENCV STREQUAL "ON")
    find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)
  else()
    find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs calib3d videoio)
  endif()
  if(OpenCV_FOUND)
    set(VIDET_HAVE_OPENCV ON)
  endif()
endif()
message(STATUS "videt: OpenCV adapter and tools: ${VIDET_HAVE_OPENCV}")

# The live viewer (`--serve`, docs/viewer.md): Boost.Beast and Boost.Asio (header-only) for HTTP
# and WebSocket, zlib for the frame messages, and Debian's three.js (libjs-three) that the page
# loads from the binary.
set(VIDET_VIEWER "AUTO" CACHE STRING "Build the live web viewer (videt run --serve, videt view): AUTO, ON or OFF")
set(VIDET_HAVE_VIEWER OFF)
if(NOT VIDET_VIEWER STREQUAL "OFF")
  find_package(Boost 1.74 QUIET CONFIG)  # (Boost::headers: Beast and Asio need no compiled Boost library)
  find_package(ZLIB QUIET)
  find_file(VIDET_THREE_JS three.min.js PATHS /usr/share/javascript/three/build NO_DEFAULT_PATH)
  find_file(VIDET_ORBIT_CONTROLS_JS OrbitControls.js PATHS /usr/share/javascript/three/examples/js/controls NO_DEFAULT_PATH)
  if(Boost_FOUND AND ZLIB_FOUND AND VIDET_THREE_JS AND VIDET_ORBIT_CONTROLS_JS)
    set(VIDET_HAVE_VIEWER ON)
  elseif(VIDET_VIEWER STREQUAL "ON")
    message(FATAL_ERROR "VIDET_VIEWER=ON needs libboost-dev (1.74 or later), zlib1g-dev and libjs-three (scripts/setup.sh installs them)")
  endif()
endif()
message(STATUS "videt: live viewer: ${VIDET_HAVE_VIEWER}")

# The Python module `videt` (python/, docs/python.md): pybind11 (Debian's pybind11-dev), the
# Python 3 headers and, to use it, NumPy. Not built under the sanitizers (a plain python3 cannot
# load an ASan module).
set(VIDET_PYTHON "AUTO" CACHE STRING "Build the Python module videt (pybind11, NumPy): AUTO, ON or OFF")

set(VIDET_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data" CACHE PATH "Bundled data (Middlebury scenes)")

include(GNUInstallDirs)
# Shared layers (-DBUILD_SHARED_LIBS=ON): the installed command finds them in <prefix>/lib, and
# the OpenCV module (in <prefix>/lib/videt) one folder up.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN/..")
add_subdirectory(src)
add_subdirectory(apps)
add_subdirectory(python)
# `cmake --install`: headers, the core library, the `videt` command and the CMake package videt::.
include(VidetInstall)
if(VIDET_BUILD_TESTS)
  # The two CPU slots the tests that run real-time loops share (tests/CMakeLists.txt, videt_test);
  # CMake writes the file's name into CTestTestfile.cmake, where a plain `ctest` finds it.
  set(CTEST_RESOURCE_SPEC_FILE ${PROJECT_SOURCE_DIR}/tests/cpu_slots.json)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VIDET_BUILD_BENCH)
  add_subdirectory(bench)
endif()
add_subdirectory(fuzz)
