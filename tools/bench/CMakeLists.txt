find_package(benchmark REQUIRED)
add_executable(neurodmc-bench-core core_bench.cc williams_otto_bench.cc recorder_bench.cc)
target_link_libraries(neurodmc-bench-core PRIVATE neurodmc_controller neurodmc_plant neurodmc_modeling
                      neurodmc_config neurodmc_monitor benchmark::benchmark_main)
target_compile_definitions(neurodmc-bench-core PRIVATE NEURODMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The closed-loop round trip over DDS against a bare DDS ping-pong (plain executables that
# print JSON; no Google Benchmark). neurodmc-bench-loop starts neurodmc-controller and
# neurodmc-bench-echo from its own directory. The parts without DDS are tested on their own.
add_library(neurodmc_bench_support process_usage.cc rtt_summary.cc cpu_pinning.cc
            echo_source.cc)
neurodmc_expose_headers(neurodmc_bench_support FOLDER tools/bench
  HEADERS process_usage.h rtt_summary.h cpu_pinning.h echo_source.h)
target_link_libraries(neurodmc_bench_support PUBLIC neurodmc_plant_runner
                      nlohmann_json::nlohmann_json)
add_library(neurodmc_bench_dds udp_qos_file.cc bench_peer_end.cc echo_peer.cc loop_bench.cc
            minimal_ping_pong.cc scale_bench.cc recorded_rows.cc lossy_repair.cc)
neurodmc_expose_headers(neurodmc_bench_dds FOLDER tools/bench
  HEADERS udp_qos_file.h bench_peer_end.h echo_peer.h loop_bench.h minimal_ping_pong.h
          scale_bench.h recorded_rows.h lossy_repair.h)
target_link_libraries(neurodmc_bench_dds PUBLIC neurodmc_bench_support neurodmc_plant_dds
                      neurodmc_plant_app neurodmc_process neurodmc_monitor neurodmc_transport
                      neurodmc_keystore)

add_executable(neurodmc-bench-echo echo_peer_main.cc)
target_link_libraries(neurodmc-bench-echo PRIVATE neurodmc_bench_dds)
add_executable(neurodmc-bench-loop loop_bench_main.cc)
target_link_libraries(neurodmc-bench-loop PRIVATE neurodmc_bench_dds)
target_compile_definitions(neurodmc-bench-loop PRIVATE NEURODMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(neurodmc-bench-loop neurodmc-bench-echo neurodmc-controller)

# One controller process hosting 1, 8, 64 loops: its CPU and the round trip per size.
add_executable(neurodmc-bench-scale scale_bench_main.cc)
target_link_libraries(neurodmc-bench-scale PRIVATE neurodmc_bench_dds neurodmc_process)
target_compile_definitions(neurodmc-bench-scale PRIVATE NEURODMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(neurodmc-bench-scale neurodmc-controller neurodmc-monitor neurodmc-bench-echo)

# The reliable protocol's repair of a burst through a lossy link (Fast DDS's test transport).
add_executable(neurodmc-bench-repair repair_bench_main.cc)
target_link_libraries(neurodmc-bench-repair PRIVATE neurodmc_bench_dds neurodmc_process)
