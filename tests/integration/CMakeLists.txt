# Tests that start the real processes and end them by PID.
neurodmc_add_test(neurodmc_integration_test
  SOURCES bad_input_test.cc closed_loop_test.cc restart_test.cc late_joiner_test.cc
          many_loops_test.cc clocked_test.cc monitor_restart_test.cc readme_recipe_test.cc
          two_controllers_test.cc kill_anywhere_test.cc bad_values_test.cc hot_standby_test.cc
          process_test_support_test.cc
  LIBS neurodmc_idl neurodmc_process nlohmann_json::nlohmann_json SQLite::SQLite3
  LABEL integration
  PARALLEL "ClosedLoopTest.Lockstep*:ClosedLoopTest.Parallel*:RestartTest.*:ManyLoopsTest.*:MonitorRestartTest.*:KillAnywhereTest.*:HotStandbyTest.TwentySeeded*:Signals/LauncherEndsTest.*:BadValuesLoopTest.*")
add_dependencies(neurodmc_integration_test neurodmc-controller neurodmc-plant neurodmc-launch
                 neurodmc-monitor
                 neurodmc-experiment)

# A lossy network (neurodmc-relay) between the real plant and controller; the lockstep test
# reads no clock.
neurodmc_add_test(neurodmc_lossy_network_test
  SOURCES lossy_network_test.cc
  LIBS neurodmc_process nlohmann_json::nlohmann_json
  LABEL integration
  PARALLEL "LossyNetworkTest.Lockstep*")
add_dependencies(neurodmc_lossy_network_test neurodmc-controller neurodmc-plant neurodmc-relay)
