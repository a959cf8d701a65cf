# neurodmc-plant-benchmark (issue 11): seeded random FOPDT plants (random_plant), their
# scenarios by a fixed tuning rule (benchmark_scenario), the in-process runs of DMC alone,
# feedforward DMC and DMC + NN on each (plant_benchmark), and the table, summary and figures
# (benchmark_report).
add_library(neurodmc_plant_benchmark random_plant.cc benchmark_scenario.cc plant_benchmark.cc
  benchmark_report.cc)
neurodmc_expose_headers(neurodmc_plant_benchmark FOLDER tools/plant_benchmark)
target_link_libraries(neurodmc_plant_benchmark PUBLIC neurodmc_experiment neurodmc_plant
  neurodmc_common PRIVATE yaml-cpp nlohmann_json::nlohmann_json)

add_executable(neurodmc-plant-benchmark app/plant_benchmark_main.cc)
target_link_libraries(neurodmc-plant-benchmark PRIVATE neurodmc_plant_benchmark neurodmc_process
  CLI11::CLI11)
