# tools/plant_benchmark: the random plants, their scenarios, the benchmark's runs (against an
# independent closed loop and wb-generalize), and the binary.
neurodmc_add_test(neurodmc_plant_benchmark_test
  SOURCES random_plant_test.cc benchmark_scenario_test.cc plant_benchmark_test.cc
  LIBS neurodmc_plant_benchmark neurodmc_config yaml-cpp nlohmann_json::nlohmann_json)
neurodmc_add_test(neurodmc_plant_benchmark_cli_test
  SOURCES plant_benchmark_cli_test.cc
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(neurodmc_plant_benchmark_cli_test neurodmc-plant-benchmark)
# Heavy numerics, no clock: with the Release (integration) tests, not under the sanitizers.
neurodmc_add_test(neurodmc_plant_benchmark_goal_test
  SOURCES plant_benchmark_goal_test.cc
  LIBS neurodmc_plant_benchmark
  LABEL integration PARALLEL "*")
