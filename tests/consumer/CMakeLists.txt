# A project outside the videt tree that uses the installed package, as a user's would:
#   cmake -S tests/consumer -B B -DCMAKE_PREFIX_PATH=<videt prefix> [-DCONSUMER_WITH_OPENCV=ON]
#         [-DCONSUMER_VIDET_VERSION=0.1]
# Built and run by tests/install_consumer_test.cmake (CTest: install_consumer).
cmake_minimum_required(VERSION 3.25)
project(videt_consumer LANGUAGES CXX)

option(CONSUMER_WITH_OPENCV "Also link the OpenCV adapter (videt::opencv)" OFF)
set(CONSUMER_VIDET_VERSION "" CACHE STRING "The videt version asked of find_package (empty: any)")

if(CONSUMER_WITH_OPENCV)
  find_package(videt ${CONSUMER_VIDET_VERSION} CONFIG REQUIRED COMPONENTS opencv)
else()
  find_package(videt ${CONSUMER_VIDET_VERSION} CONFIG REQUIRED COMPONENTS stereo)
endif()
message(STATUS "consumer: videt ${videt_VERSION} from ${videt_DIR}")

add_executable(stereo_consumer stereo_consumer.cpp)
# Only the stereo layer (and the core below it): a program that matches pairs needs nothing of
# the relief, the haptics or the pipeline.
target_link_libraries(stereo_consumer PRIVATE videt::stereo)

if(CONSUMER_WITH_OPENCV)
  add_executable(opencv_consumer opencv_consumer.cpp)
  target_link_libraries(opencv_consumer PRIVATE videt::opencv)
endif()
