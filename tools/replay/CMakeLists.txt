# neurodmc-replay: a recorded loop (a monitor's SQLite log or a CSV) played back onto the
# topics. The reading, the comparison, the inbox of answers and the recording as a plant
# runner's source are a library without DDS, tested on their own.
add_library(neurodmc_replay
  recording.cc
  log_recording.cc
  csv_recording.cc
  read_recording.cc
  control_comparison.cc
  replay_pace.cc
  replay_inbox.cc
  recording_source.cc
)
neurodmc_expose_headers(neurodmc_replay FOLDER tools/replay)
target_link_libraries(neurodmc_replay PUBLIC neurodmc_monitor neurodmc_plant_runner)

# The Fast DDS side: the runner's ports and the replayer that drives them.
add_library(neurodmc_replay_app app/replay_ports.cc app/replayer.cc)
neurodmc_expose_headers(neurodmc_replay_app FOLDER tools/replay/app)
target_link_libraries(neurodmc_replay_app PUBLIC neurodmc_replay neurodmc_plant_dds
                      neurodmc_transport neurodmc_plant_config nlohmann_json::nlohmann_json)

add_executable(neurodmc-replay app/replay_main.cc)
target_link_libraries(neurodmc-replay PRIVATE neurodmc_replay_app)
