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
videt_test(test_simd_equivalence)
videt_test(test_middlebury)
videt_test(test_scene)
videt_test(test_scene_benchmark)
videt_test(test_background_fill)
videt_test(test_eval_cli)
if(VIDET_HAVE_OPENCV)
  videt_test(test_baseline_cli)
  add_dependencies(test_baseline_cli videt_baseline)
  target_compile_definitions(test_baseline_cli PRIVATE VIDET_BASELINE="$<TARGET_FILE:videt_baseline>")
endif()
videt_test(test_middlebury_regression)

# Relief model, queries, exports (independent readers where installed) and pictures.
videt_test(test_relief_model)
videt_test(test_relief_queries)
videt_test(test_relief_export)
target_compile_definitions(test_relief_export PRIVATE VIDET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_package(tinyobjloader CONFIG QUIET)  # Debian libtinyobjloader-dev: the independent OBJ reader
if(tinyobjloader_FOUND)
  target_link_libraries(test_relief_export PRIVATE tinyobjloader::tinyobjloader)
  target_compile_definitions(test_relief_export PRIVATE VIDET_HAVE_TINYOBJLOADER=1)
endif()
videt_test(test_relief_render)
videt_test(test_relief_cli)
add_dependencies(test_relief_cli videt_cli)

# Real-time pipeline: sources, synthetic scene, latest-value publication.
videt_test(test_synthetic_scene)
videt_test(test_pipeline_sources)
