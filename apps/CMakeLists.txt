add_executable(videt_cli
  main.cpp
  relief.cpp
  explore.cpp
)
set_target_properties(videt_cli PROPERTIES OUTPUT_NAME videt RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_include_directories(videt_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(videt_cli PRIVATE VIDET_DATA_DIR="${VIDET_DATA_DIR}")
target_link_libraries(videt_cli PRIVATE videt CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog)
