# neurodmc-steptest: its parts without DDS (unit), and the tool over DDS against the
# lockstep plants (integration). The plan and the identification are controller/'s: their
# tests are in tests/controller/.
neurodmc_add_test(neurodmc_steptest_recorder_test
  SOURCES step_test_recorder_test.cc
  LIBS neurodmc_steptest)
neurodmc_add_test(neurodmc_steptest_parts_test
  SOURCES step_test_setup_test.cc step_test_session_test.cc step_test_control_test.cc
          step_test_results_test.cc
  LIBS neurodmc_steptest spdlog::spdlog)
neurodmc_add_test(neurodmc_steptest_integration_test
  SOURCES steptest_integration_test.cc
  LIBS neurodmc_config neurodmc_modeling neurodmc_process nlohmann_json::nlohmann_json yaml-cpp
  LABEL integration
  PARALLEL "StepTestIntegrationTest.WoodBerry*:StepTestIntegrationTest.Identifying*:StepTestIntegrationTest.WilliamsOtto*:StepTestIntegrationTest.ControllerFrom*:StepTestIntegrationTest.NoPlant*")
add_dependencies(neurodmc_steptest_integration_test neurodmc-steptest neurodmc-plant
                 neurodmc-experiment)
