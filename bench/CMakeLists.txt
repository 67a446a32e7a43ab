find_package(benchmark REQUIRED)

# Speed checks (no asserts): run by hand, e.g. build/bench/bench_haptic_tick.
add_executable(bench_haptic_tick bench_haptic_tick.cpp)
target_link_libraries(bench_haptic_tick PRIVATE videt benchmark::benchmark)

# Relief model build and haptic queries (issue 4: build < 20 ms at 640x480 step 1, query < 1 µs).
add_executable(bench_relief bench_relief.cpp)
target_link_libraries(bench_relief PRIVATE videt benchmark::benchmark nlohmann_json::nlohmann_json)
target_compile_definitions(bench_relief PRIVATE VIDET_DATA_DIR="${VIDET_DATA_DIR}")
