# The loop benchmark's parts without DDS (and its QoS file), tested on their own.
if(TARGET neurodmc_bench_dds)
  neurodmc_add_test(neurodmc_bench_test
    SOURCES rtt_summary_test.cc process_usage_test.cc udp_qos_file_test.cc echo_source_test.cc
            recorded_rows_test.cc
    LIBS neurodmc_bench_dds)
endif()

# Functional smoke tests of neurodmc-bench-loop and -scale: they run and print sensible JSON. The
# timings themselves are a benchmark, never a pass/fail test. It starts real processes.
if(TARGET neurodmc-bench-loop)
  neurodmc_add_test(neurodmc_bench_loop_test
    SOURCES loop_bench_test.cc scale_bench_test.cc
    LIBS nlohmann_json::nlohmann_json
    LABEL integration)
  add_dependencies(neurodmc_bench_loop_test neurodmc-bench-loop neurodmc-bench-scale
                   neurodmc-bench-echo neurodmc-controller)
endif()

# neurodmc-bench-repair's trial, in a process of its own (it switches intra-process delivery
# off for the whole process while it runs).
if(TARGET neurodmc_bench_dds)
  neurodmc_add_test(neurodmc_bench_repair_test
    SOURCES repair_bench_test.cc
    LIBS neurodmc_bench_dds neurodmc_test_support
    LABEL integration)
endif()
