add_library(neurodmc_experiment closed_loop.cc cycle_accumulator.cc experiments.cc output.cc progress.cc)
target_include_directories(neurodmc_experiment PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(neurodmc_experiment PUBLIC neurodmc_config nlohmann_json::nlohmann_json)

add_executable(neurodmc-experiment app/experiment_main.cc)
target_link_libraries(neurodmc-experiment PRIVATE neurodmc_experiment CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(neurodmc-experiment PRIVATE NEURODMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
