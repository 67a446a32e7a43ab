# Text tables and JSON of evaluation results, shared by `videt eval` and `videt-baseline`.
add_library(videt_eval_report STATIC eval_report.cpp)
target_link_libraries(videt_eval_report PUBLIC videt nlohmann_json::nlohmann_json PRIVATE fmt::fmt)

add_executable(videt_cli
  main.cpp
  stereo.cpp
  eval.cpp
)
set_target_properties(videt_cli PROPERTIES OUTPUT_NAME videt RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(videt_cli PRIVATE VIDET_DATA_DIR="${VIDET_DATA_DIR}")
target_link_libraries(videt_cli PRIVATE videt videt_eval_report CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt
                      spdlog::spdlog)
