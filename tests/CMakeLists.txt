find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per unit; each is registered with CTest test by test.
function(videt_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  add_dependencies(${name} videt_cli)
  target_link_libraries(${name} PRIVATE videt GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE VIDET_DATA_DIR="${VIDET_DATA_DIR}"
                             VIDET_CLI="$<TARGET_FILE:videt_cli>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

videt_test(test_image_io)
target_link_libraries(test_image_io PRIVATE PNG::PNG)  # an independent reader of what we write
videt_test(test_thread_pool)
videt_test(test_preprocess)
videt_test(test_sad)
videt_test(test_validate)
videt_test(test_subpixel)
videt_test(test_regularise)
videt_test(test_matcher)
videt_test(test_stereo_cli)
videt_test(test_middlebury)
videt_test(test_scene)
videt_test(test_scene_benchmark)
videt_test(test_background_fill)
videt_test(test_eval_cli)
