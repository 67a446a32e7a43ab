find_package(benchmark REQUIRED)

# videt's VSA against OpenCV StereoBM / StereoSGBM in one process (built when OpenCV is present).
if(VIDET_HAVE_OPENCV)
  add_executable(bench_stereo bench_stereo.cpp)
  set_target_properties(bench_stereo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  target_link_libraries(bench_stereo PRIVATE videt ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
endif()
