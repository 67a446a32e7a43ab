add_executable(videt_cli
  main.cpp
  relief.cpp
  explore.cpp
)
set_target_properties(videt_cli PROPERTIES OUTPUT_NAME videt RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_include_directories(videt_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(videt_cli PRIVATE VIDET_DATA_DIR="${VIDET_DATA_DIR}")
target_link_libraries(videt_cli PRIVATE videt CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog)

# The pictures of docs/relief.md (videt_relief_pictures docs/images teddy cones).
add_executable(videt_relief_pictures relief_pictures.cpp)
target_compile_definitions(videt_relief_pictures PRIVATE VIDET_DATA_DIR="${VIDET_DATA_DIR}")
target_link_libraries(videt_relief_pictures PRIVATE videt nlohmann_json::nlohmann_json)
