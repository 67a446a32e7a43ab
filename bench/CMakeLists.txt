find_package(benchmark REQUIRED)

# Speed checks (no asserts): run by hand, e.g. build/bench/bench_haptic_tick.
add_executable(bench_haptic_tick bench_haptic_tick.cpp)
target_link_libraries(bench_haptic_tick PRIVATE videt benchmark::benchmark)
