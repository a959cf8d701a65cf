# neurodmc-replay: the reading of recordings and the comparison (no DDS), then the binary
# against the real processes.
neurodmc_add_test(neurodmc_replay_test
  SOURCES recording_test.cc log_recording_test.cc csv_recording_test.cc replay_pace_test.cc
          control_comparison_test.cc replay_inbox_test.cc recording_source_test.cc
  LIBS neurodmc_replay)

neurodmc_add_test(neurodmc_replay_cli_test
  SOURCES replay_cli_test.cc
  LIBS neurodmc_replay neurodmc_process nlohmann_json::nlohmann_json
  LABEL integration
  PARALLEL "ReplayCliTest.Lockstep*:ReplayCliTest.Another*:ReplayCliTest.BadInput*")
add_dependencies(neurodmc_replay_cli_test neurodmc-replay neurodmc-controller neurodmc-plant
                 neurodmc-launch neurodmc-monitor)

# The replay's Fast DDS ports against a fake controller in this process.
neurodmc_add_test(neurodmc_replay_ports_test
  SOURCES replay_ports_test.cc
  LIBS neurodmc_replay_app)
