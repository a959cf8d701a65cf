find_package(benchmark REQUIRED)
add_executable(neurodmc-bench-core core_bench.cc williams_otto_bench.cc)
target_link_libraries(neurodmc-bench-core PRIVATE neurodmc_controller neurodmc_plant neurodmc_modeling
                      benchmark::benchmark_main)

# The closed-loop round trip over DDS against a bare DDS ping-pong (plain executables that
# print JSON; no Google Benchmark). neurodmc-bench-loop starts neurodmc-controller and
# neurodmc-bench-echo from its own directory.
add_executable(neurodmc-bench-echo echo_peer_main.cc)
target_link_libraries(neurodmc-bench-echo PRIVATE neurodmc_idl neurodmc_process)
add_executable(neurodmc-bench-loop loop_bench_main.cc)
target_link_libraries(neurodmc-bench-loop PRIVATE neurodmc_idl neurodmc_process neurodmc_plant_app
                      neurodmc_plant_config nlohmann_json::nlohmann_json)
target_compile_definitions(neurodmc-bench-loop PRIVATE NEURODMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(neurodmc-bench-loop neurodmc-bench-echo neurodmc-controller)

# One controller process hosting 1, 8, 64 loops: its CPU and the round trip per size.
add_executable(neurodmc-bench-scale scale_bench_main.cc)
target_link_libraries(neurodmc-bench-scale PRIVATE neurodmc_idl neurodmc_process neurodmc_plant_app
                      neurodmc_plant_config nlohmann_json::nlohmann_json)
target_compile_definitions(neurodmc-bench-scale PRIVATE NEURODMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(neurodmc-bench-scale neurodmc-controller)
