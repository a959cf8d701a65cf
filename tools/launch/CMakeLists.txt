add_executable(neurodmc-launch launch_main.cc)
target_link_libraries(neurodmc-launch PRIVATE neurodmc_process neurodmc_config nlohmann_json::nlohmann_json)
