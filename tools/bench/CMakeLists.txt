find_package(benchmark REQUIRED)
add_executable(neurodmc-bench-core core_bench.cc williams_otto_bench.cc)
target_link_libraries(neurodmc-bench-core PRIVATE neurodmc_controller neurodmc_plant
                      benchmark::benchmark_main)
