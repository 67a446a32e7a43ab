find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per unit; each is registered with CTest test by test.
function(videt_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE videt GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE VIDET_DATA_DIR="${VIDET_DATA_DIR}"
                             VIDET_CLI="$<TARGET_FILE:videt_cli>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

videt_test(test_image_io)
videt_test(test_thread_pool)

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

# Haptics: contact, devices, control, exploration.
videt_test(test_tension_distribution)
videt_test(test_wire_geometry)
videt_test(test_wire_device)
videt_test(test_tension_controller)
videt_test(test_proxy_contact)
videt_test(test_relief_surface)
videt_test(test_haptic_safety)
videt_test(test_plane_stability)
videt_test(test_exploration)
videt_test(test_explore_cli)
add_dependencies(test_explore_cli videt_cli)
