# The core library: no OpenCV, no logging library; throws videt::Error on bad input.
add_library(videt STATIC
  core/thread_pool.cpp
  core/synthetic.cpp
  image/image.cpp
  image/atomic_file.cpp
  image/output_set.cpp
  image/image_io.cpp
  calibration/calibration.cpp
  calibration/rectify.cpp
  stereo/params.cpp
  stereo/preprocess.cpp
  stereo/sad.cpp
  stereo/validate.cpp
  stereo/median.cpp
  stereo/fill.cpp
  stereo/smooth.cpp
  stereo/matcher.cpp
  stereo/preview.cpp
  stereo/kernels/kernels_scalar.cpp
  stereo/kernels/kernels_sse2.cpp
  stereo/kernels/kernels_avx2.cpp
  stereo/kernels/kernels_avx512.cpp
  core/simd.cpp
  eval/middlebury.cpp
  eval/scene.cpp
  eval/scene_benchmark.cpp
  eval/background_fill.cpp
  haptics/device/wire_device_config.cpp
  haptics/device/wire_geometry.cpp
  haptics/control/tension_distribution.cpp
  haptics/device/wire_actuator.cpp
  haptics/device/simulated_wire_device.cpp
  haptics/control/tension_controller.cpp
  haptics/contact/surface.cpp
  haptics/contact/relief_surface.cpp
  haptics/contact/proxy_contact.cpp
  haptics/control/force_safety.cpp
  haptics/control/haptic_controller.cpp
  haptics/control/tension_monitor.cpp
  haptics/control/tension_loop_check.cpp
  haptics/user/exploration_path.cpp
  haptics/user/virtual_user.cpp
  haptics/session/trace.cpp
  haptics/session/simulated_plant.cpp
  haptics/session/haptic_session.cpp
  haptics/session/explore_session.cpp
  haptics/device/serial_wire_device.cpp
  haptics/emulator/device_emulator.cpp
  # the wire device's serial protocol and its device side (freestanding: a firmware builds them too)
  device_core/protocol.cpp
  device_core/device_core.cpp
  relief/relief_input.cpp
  relief/import_glb.cpp
  relief/import_grid.cpp
  relief/import_obj.cpp
  relief/import_ply.cpp
  plot/trace_plot.cpp
  relief/height_mapping.cpp
  relief/relief_model.cpp
  relief/relief_queries.cpp
  relief/mesh_arrays.cpp
  relief/png_memory.cpp
  relief/export.cpp
  relief/export_vrml.cpp
  relief/export_gltf.cpp
  relief/export_ply.cpp
  relief/export_obj.cpp
  relief/export_stl.cpp
  relief/render.cpp
  pipeline/source.cpp
  pipeline/source_pairs.cpp
  pipeline/source_still.cpp
  pipeline/source_rectified.cpp
  pipeline/synthetic_scene.cpp
  pipeline/metrics.cpp
  pipeline/recorder.cpp
  pipeline/haptic_loop.cpp
  pipeline/video_side.cpp
  pipeline/haptic_side.cpp
  pipeline/pipeline.cpp
  pipeline/real_time.cpp
)
# Each SIMD level's kernels are compiled for its own instruction set and chosen at run time.
set_source_files_properties(stereo/kernels/kernels_scalar.cpp PROPERTIES COMPILE_OPTIONS "-fno-tree-vectorize")
set_source_files_properties(stereo/kernels/kernels_sse2.cpp PROPERTIES COMPILE_OPTIONS "-msse2")
set_source_files_properties(stereo/kernels/kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
# (-Wno-maybe-uninitialized: GCC 12 warns inside its own AVX-512 headers about _mm*_undefined_*.)
set_source_files_properties(stereo/kernels/kernels_avx512.cpp PROPERTIES COMPILE_OPTIONS
                            "-mavx512f;-mavx512bw;-mavx512vl;$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
# The public headers from the source tree when building, from <prefix>/include once installed
# (cmake/VidetInstall.cmake); src/ stays private to the build.
target_include_directories(videt PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(videt PUBLIC Threads::Threads Eigen3::Eigen PRIVATE PNG::PNG TurboJPEG::TurboJPEG nlohmann_json::nlohmann_json)
target_compile_features(videt PUBLIC cxx_std_20)

# The OpenCV adapter: video files and cameras as stereo sources, and stereo calibration (only
# with OpenCV; the core library above never links it). Its two files are compiled once,
# position-independent, into two things: the library videt_opencv, for programs that link the
# adapter (installed as videt::opencv), and the module videt-opencv.so that the `videt` command
# loads on first use (opencv/adapter_module.hpp). The module holds no copy of the core: the
# command exports the core symbols it needs (apps/CMakeLists.txt).
if(VIDET_HAVE_OPENCV)
  add_library(videt_opencv_objects OBJECT opencv/video_sources.cpp opencv/stereo_calibration.cpp)
  set_target_properties(videt_opencv_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(videt_opencv_objects PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_include_directories(videt_opencv_objects SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(videt_opencv_objects PRIVATE Eigen3::Eigen)
  target_compile_features(videt_opencv_objects PRIVATE cxx_std_20)

  add_library(videt_opencv STATIC $<TARGET_OBJECTS:videt_opencv_objects>)
  target_link_libraries(videt_opencv PUBLIC videt PRIVATE ${OpenCV_LIBS})

  add_library(videt_opencv_module MODULE opencv/adapter_module.cpp $<TARGET_OBJECTS:videt_opencv_objects>)
  set_target_properties(videt_opencv_module PROPERTIES PREFIX "" OUTPUT_NAME videt-opencv
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/videt)
  target_include_directories(videt_opencv_module PRIVATE ${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(videt_opencv_module PRIVATE VIDET_VERSION="${PROJECT_VERSION}")
  target_link_libraries(videt_opencv_module PRIVATE Eigen3::Eigen Threads::Threads ${OpenCV_LIBS})
  target_compile_features(videt_opencv_module PRIVATE cxx_std_20)
endif()

# The live viewer (docs/viewer.md): its server and messages, and the page's files copied into
# share/videt/viewer beside the `videt` program, where the server reads them (viewer_assets_dir).
if(VIDET_HAVE_VIEWER)
  add_library(videt_viewer STATIC viewer/messages.cpp viewer/access.cpp viewer/page_slots.cpp viewer/server.cpp
              viewer/live_viewer.cpp viewer/replay.cpp)
  target_link_libraries(videt_viewer PUBLIC videt Threads::Threads PRIVATE Boost::headers ZLIB::ZLIB nlohmann_json::nlohmann_json)
  target_include_directories(videt_viewer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(CMAKE_CXX_FLAGS MATCHES "sanitize=thread")  # (Asio's atomic_thread_fence: a warning per use, not a race)
    set_source_files_properties(viewer/server.cpp PROPERTIES COMPILE_OPTIONS -Wno-tsan)
  endif()
  set(viewer_files ${PROJECT_SOURCE_DIR}/web/index.html ${PROJECT_SOURCE_DIR}/web/viewer.js
      ${PROJECT_SOURCE_DIR}/web/viewer.css ${VIDET_THREE_JS} ${VIDET_ORBIT_CONTROLS_JS})
  set(viewer_dir ${PROJECT_BINARY_DIR}/share/videt/viewer)
  add_custom_command(OUTPUT ${viewer_dir}/index.html
    COMMAND ${CMAKE_COMMAND} -E make_directory ${viewer_dir}
    COMMAND ${CMAKE_COMMAND} -E copy ${viewer_files} ${viewer_dir}/
    DEPENDS ${viewer_files} COMMENT "The viewer's page into share/videt/viewer")
  add_custom_target(videt_viewer_page ALL DEPENDS ${viewer_dir}/index.html)
  add_dependencies(videt_viewer videt_viewer_page)
  install(FILES ${viewer_files} DESTINATION ${CMAKE_INSTALL_DATADIR}/videt/viewer)
endif()
