# neurodmc-launch: the plan (the processes' command lines, the bounds) and the supervisor
# that runs it are a library, tested with stand-in processes; the shell parses and runs.
add_library(neurodmc_launch launch_plan.cc launch_supervisor.cc ise_summary.cc)
neurodmc_expose_headers(neurodmc_launch FOLDER tools/launch)
target_link_libraries(neurodmc_launch PUBLIC neurodmc_process neurodmc_config
                      PRIVATE nlohmann_json::nlohmann_json)

add_executable(neurodmc-launch launch_main.cc)
target_link_libraries(neurodmc-launch PRIVATE neurodmc_launch neurodmc_keystore)
