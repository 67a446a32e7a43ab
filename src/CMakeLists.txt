# The core library: no OpenCV, no logging library; throws videt::Error on bad input.
add_library(videt STATIC
  core/thread_pool.cpp
  image/image.cpp
  image/atomic_file.cpp
  image/image_io.cpp
  stereo/params.cpp
  stereo/preprocess.cpp
  stereo/sad.cpp
  stereo/validate.cpp
  stereo/subpixel.cpp
  stereo/median.cpp
  stereo/fill.cpp
  stereo/matcher.cpp
  stereo/preview.cpp
  eval/middlebury.cpp
  eval/scene.cpp
  eval/scene_benchmark.cpp
  eval/background_fill.cpp
)
target_include_directories(videt PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(videt PUBLIC Threads::Threads Eigen3::Eigen PRIVATE PNG::PNG nlohmann_json::nlohmann_json)
target_compile_features(videt PUBLIC cxx_std_20)
