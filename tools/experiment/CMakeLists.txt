add_library(neurodmc_experiment closed_loop.cc experiments.cc experiment_catalog.cc parallel_jobs.cc
            progress.cc)
neurodmc_expose_headers(neurodmc_experiment FOLDER tools/experiment)
target_link_libraries(neurodmc_experiment PUBLIC neurodmc_config neurodmc_metrics
                      nlohmann_json::nlohmann_json Threads::Threads)

add_executable(neurodmc-experiment app/experiment_main.cc)
target_link_libraries(neurodmc-experiment PRIVATE neurodmc_experiment neurodmc_process CLI11::CLI11
                      spdlog::spdlog)
target_compile_definitions(neurodmc-experiment PRIVATE NEURODMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
