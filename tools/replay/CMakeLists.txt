# neurodmc-replay: a recorded loop (a monitor's SQLite log or a CSV) played back onto the
# topics. The reading and the comparison are a library without DDS, tested on their own.
add_library(neurodmc_replay
  recording.cc
  log_recording.cc
  csv_recording.cc
  read_recording.cc
  control_comparison.cc
  replay_pace.cc
)
neurodmc_expose_headers(neurodmc_replay FOLDER tools/replay)
target_link_libraries(neurodmc_replay PUBLIC neurodmc_monitor)

add_executable(neurodmc-replay app/replay_main.cc)
target_link_libraries(neurodmc-replay PRIVATE neurodmc_replay neurodmc_transport neurodmc_plant_config
                      nlohmann_json::nlohmann_json)
