# CTest install_consumer (tests/CMakeLists.txt): the installed package as a project outside this
# tree uses it. In SCRATCH_DIR only (removed first):
#   1. cmake --install BUILD_DIR --prefix SCRATCH_DIR/prefix, and the installed layout: library,
#      command, package files, every header's #include of videt/... installed too;
#   2. tests/consumer configured with -DCMAKE_PREFIX_PATH=SCRATCH_DIR/prefix (same generator and
#      compiler as the main build; the package must come from that prefix) and built;
#   3. the consumer and the installed `videt stereo` on one scene with the same STEREO_ARGS: the
#      two disparity maps (PFM) must be byte-identical; with OpenCV, the adapter's consumer runs
#      and the installed `videt` loads the installed adapter module.
# Any failing step stops with FATAL_ERROR naming the step, the command and its output.
#
# cmake -DBUILD_DIR=... -DCONFIG=... -DSCRATCH_DIR=... -DCONSUMER_SOURCE_DIR=... -DGENERATOR=...
#       -DMAKE_PROGRAM=... -DCXX_COMPILER=... -DCXX_FLAGS=... -DVIDET_VERSION=...
#       -DINSTALL_BINDIR=... -DINSTALL_LIBDIR=... -DINSTALL_INCLUDEDIR=... -DINSTALL_CMAKEDIR=...
#       -DWITH_OPENCV=ON|OFF -DWITH_VIEWER=ON|OFF -DINSTALL_DATADIR=share -DSCENE_DIR=... "-DSTEREO_ARGS=--max-disparity 15 ..." -P this file
cmake_minimum_required(VERSION 3.25)

foreach(var BUILD_DIR SCRATCH_DIR CONSUMER_SOURCE_DIR GENERATOR CXX_COMPILER INSTALL_BINDIR INSTALL_LIBDIR INSTALL_DATADIR
            INSTALL_INCLUDEDIR INSTALL_CMAKEDIR SCENE_DIR STEREO_ARGS)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "install_consumer: -D${var}=... is missing")
  endif()
endforeach()
separate_arguments(stereo_args UNIX_COMMAND "${STEREO_ARGS}")
set(config_args "")
if(CONFIG)
  set(config_args --config "${CONFIG}")
endif()

# run(STEP name COMMAND ...): runs the command in SCRATCH_DIR, its output in SCRATCH_DIR/<name>.log;
# a non-zero exit stops the test with the step, the command and the end of its output.
function(run)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "STEP;NAME" "COMMAND")
  execute_process(COMMAND ${arg_COMMAND} WORKING_DIRECTORY "${SCRATCH_DIR}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  file(WRITE "${SCRATCH_DIR}/${arg_NAME}.log" "${out}")
  if(NOT rc STREQUAL "0")
    string(LENGTH "${out}" length)
    if(length GREATER 6000)
      math(EXPR start "${length} - 6000")
      string(SUBSTRING "${out}" ${start} -1 out)
      string(FIND "${out}" "\n" line_end)  # from the first whole line
      math(EXPR line_end "${line_end} + 1")
      string(SUBSTRING "${out}" ${line_end} -1 out)
      set(out "...\n${out}")
    endif()
    list(JOIN arg_COMMAND " " command)
    message(FATAL_ERROR "install_consumer: step ${arg_STEP} failed (exit ${rc}): ${command}\n"
                        "${out}\n(full output: ${SCRATCH_DIR}/${arg_NAME}.log)")
  endif()
  message(STATUS "install_consumer: ${arg_STEP}: ok")
endfunction()

function(require_file step path)
  if(NOT EXISTS "${path}")
    message(FATAL_ERROR "install_consumer: step ${step}: ${path} was not installed")
  endif()
endfunction()

file(REMOVE_RECURSE "${SCRATCH_DIR}")
file(MAKE_DIRECTORY "${SCRATCH_DIR}")
set(prefix "${SCRATCH_DIR}/prefix")
set(consumer_build "${SCRATCH_DIR}/consumer-build")

# 1. Install, and look at what was installed.
run(STEP "1 (cmake --install; every installed target must be built first: cmake --build ${BUILD_DIR})"
    NAME install COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}" ${config_args})
set(videt_cmd "${prefix}/${INSTALL_BINDIR}/videt")
require_file(1 "${videt_cmd}")
foreach(layer core stereo calibration relief haptics pipeline)  # static or, -DBUILD_SHARED_LIBS=ON, shared
  if(NOT EXISTS "${prefix}/${INSTALL_LIBDIR}/libvidet_${layer}.so")
    require_file(1 "${prefix}/${INSTALL_LIBDIR}/libvidet_${layer}.a")
  endif()
endforeach()
foreach(f videtConfig.cmake videtConfigVersion.cmake videtTargets.cmake modules/FindTurboJPEG.cmake)
  require_file(1 "${prefix}/${INSTALL_CMAKEDIR}/${f}")
endforeach()
if(WITH_OPENCV)
  if(NOT EXISTS "${prefix}/${INSTALL_LIBDIR}/libvidet_opencv.so")
    require_file(1 "${prefix}/${INSTALL_LIBDIR}/libvidet_opencv.a")
  endif()
  require_file(1 "${prefix}/${INSTALL_LIBDIR}/videt/videt-opencv.so")
  require_file(1 "${prefix}/${INSTALL_CMAKEDIR}/videtOpenCVTargets.cmake")
endif()
# The viewer's page, its modules and Debian's three.js as files, not links into /usr/share that a
# relative link would miss (the installed `videt run --serve` reads them).
if(WITH_VIEWER)
  foreach(f index.html viewer.css three.min.js OrbitControls.js viewer/main.js viewer/connection.js)
    set(path "${prefix}/${INSTALL_DATADIR}/videt/viewer/${f}")
    require_file(1 "${path}")
    if(IS_SYMLINK "${path}")
      message(FATAL_ERROR "install_consumer: step 1: ${path} was installed as a link, not as the file")
    endif()
  endforeach()
endif()
set(include_root "${prefix}/${INSTALL_INCLUDEDIR}")
require_file(1 "${include_root}/videt/stereo/matcher.hpp")
file(GLOB_RECURSE headers RELATIVE "${include_root}" "${include_root}/videt/*")
set(bad_includes "")
foreach(header IN LISTS headers)
  file(STRINGS "${include_root}/${header}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
  file(STRINGS "${include_root}/${header}" angle_includes REGEX "^[ \t]*#[ \t]*include[ \t]*<videt/")
  foreach(line IN LISTS includes angle_includes)
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[\"<]([^\">]*)[\">].*" "\\1" included "${line}")
    if(NOT included MATCHES "^videt/" OR NOT EXISTS "${include_root}/${included}")
      string(APPEND bad_includes "\n  ${header}: ${line}")
    endif()
  endforeach()
endforeach()
if(bad_includes)
  message(FATAL_ERROR "install_consumer: step 1: installed headers include what is not installed "
                      "(only \"videt/...\" headers under ${include_root} are):${bad_includes}")
endif()
list(LENGTH headers header_count)
message(STATUS "install_consumer: 1: ${header_count} headers, every #include of videt/... installed")

# 2. The consumer, configured against the prefix only, and built.
set(configure_args -S "${CONSUMER_SOURCE_DIR}" -B "${consumer_build}" -G "${GENERATOR}"
    "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_PREFIX_PATH=${prefix}"
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF "-DCONSUMER_WITH_OPENCV=${WITH_OPENCV}"
    "-DCONSUMER_VIDET_VERSION=${VIDET_VERSION}")
if(MAKE_PROGRAM)
  list(APPEND configure_args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()
if(CONFIG)
  list(APPEND configure_args "-DCMAKE_BUILD_TYPE=${CONFIG}")
endif()
run(STEP "2 (configure the consumer with find_package(videt))" NAME consumer-configure
    COMMAND "${CMAKE_COMMAND}" ${configure_args})
file(STRINGS "${consumer_build}/CMakeCache.txt" videt_dir REGEX "^videt_DIR:")
string(REGEX REPLACE "^videt_DIR:[A-Z]+=" "" videt_dir "${videt_dir}")
file(REAL_PATH "${prefix}/${INSTALL_CMAKEDIR}" expected_dir)
if(NOT EXISTS "${videt_dir}")
  message(FATAL_ERROR "install_consumer: step 2: the consumer found no videt_DIR ('${videt_dir}')")
endif()
file(REAL_PATH "${videt_dir}" videt_dir)
if(NOT videt_dir STREQUAL expected_dir)
  message(FATAL_ERROR "install_consumer: step 2: the consumer found videt in ${videt_dir}, not in the "
                      "installed prefix (${expected_dir})")
endif()
run(STEP "2 (build the consumer)" NAME consumer-build COMMAND "${CMAKE_COMMAND}" --build "${consumer_build}" ${config_args})
# The stereo consumer links videt::stereo alone: its link statement (Ninja's build.ninja, or
# the Makefiles' link.txt) holds the stereo and core layers and none of those above them.
set(link_text "")
if(EXISTS "${consumer_build}/build.ninja")
  file(READ "${consumer_build}/build.ninja" text)
  string(REGEX MATCH "\nbuild stereo_consumer:[^\n]*\n([ ][^\n]*\n)*" link_text "${text}")
else()
  file(GLOB_RECURSE link_files "${consumer_build}/CMakeFiles/stereo_consumer.dir/link.txt")
  foreach(f IN LISTS link_files)
    file(READ "${f}" text)
    string(APPEND link_text "${text}")
  endforeach()
endif()
foreach(layer stereo core)
  if(NOT link_text MATCHES "libvidet_${layer}\\.(a|so)")
    message(FATAL_ERROR "install_consumer: step 2: the stereo consumer does not link videt_${layer}")
  endif()
endforeach()
foreach(layer calibration relief haptics pipeline)
  if(link_text MATCHES "libvidet_${layer}\\.(a|so)")
    message(FATAL_ERROR "install_consumer: step 2: the stereo consumer links videt_${layer}, a layer above the one it asked for")
  endif()
endforeach()

# 3. The same pair, the same parameters: the consumer and the installed `videt stereo`.
function(consumer_program name out)
  foreach(candidate "${consumer_build}/${name}" "${consumer_build}/${CONFIG}/${name}")
    if(EXISTS "${candidate}" AND NOT IS_DIRECTORY "${candidate}")
      set(${out} "${candidate}" PARENT_SCOPE)
      return()
    endif()
  endforeach()
  message(FATAL_ERROR "install_consumer: step 2: the consumer build made no ${name} in ${consumer_build}")
endfunction()
consumer_program(stereo_consumer stereo_consumer)
set(left "${SCENE_DIR}/left.png")
set(right "${SCENE_DIR}/right.png")
run(STEP "3 (the consumer's disparity map)" NAME consumer-run
    COMMAND "${stereo_consumer}" "${left}" "${right}" "${SCRATCH_DIR}/consumer.pfm" ${stereo_args})
run(STEP "3 (the installed videt stereo's disparity map)" NAME videt-stereo
    COMMAND "${videt_cmd}" stereo "${left}" "${right}" -o "${SCRATCH_DIR}/videt.pfm" ${stereo_args})
execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${SCRATCH_DIR}/consumer.pfm" "${SCRATCH_DIR}/videt.pfm"
                RESULT_VARIABLE same)
if(NOT same STREQUAL "0")
  file(SIZE "${SCRATCH_DIR}/consumer.pfm" consumer_size)
  file(SIZE "${SCRATCH_DIR}/videt.pfm" videt_size)
  file(SHA256 "${SCRATCH_DIR}/consumer.pfm" consumer_hash)
  file(SHA256 "${SCRATCH_DIR}/videt.pfm" videt_hash)
  message(FATAL_ERROR "install_consumer: step 3: the consumer's map differs from `videt stereo`'s "
                      "(${STEREO_ARGS} on ${SCENE_DIR}):\n"
                      "  ${SCRATCH_DIR}/consumer.pfm  ${consumer_size} bytes  sha256 ${consumer_hash}\n"
                      "  ${SCRATCH_DIR}/videt.pfm  ${videt_size} bytes  sha256 ${videt_hash}")
endif()
message(STATUS "install_consumer: 3: the two disparity maps are byte-identical")
if(WITH_OPENCV)
  consumer_program(opencv_consumer opencv_consumer)
  run(STEP "3 (the OpenCV adapter's consumer)" NAME opencv-consumer-run COMMAND "${opencv_consumer}")
  # The installed command finds its installed adapter module: a video that is not there is
  # refused by the adapter itself ("cannot open the video"), not for want of the module.
  execute_process(COMMAND "${videt_cmd}" run --simulated --seconds 1 --source "sbs:${SCRATCH_DIR}/missing.avi"
                  WORKING_DIRECTORY "${SCRATCH_DIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(rc STREQUAL "0" OR NOT out MATCHES "missing.avi: cannot open the video")
    message(FATAL_ERROR "install_consumer: step 3: the installed videt did not load its OpenCV adapter "
                        "(exit ${rc}):\n${out}")
  endif()
  message(STATUS "install_consumer: 3: the installed videt loads the installed OpenCV adapter")
endif()
