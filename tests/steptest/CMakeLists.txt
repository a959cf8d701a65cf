# neurodmc-steptest: the plan and the identification against analytic truths (unit), and
# the tool over DDS against the lockstep plants (integration).
neurodmc_add_test(neurodmc_steptest_test
  SOURCES step_test_plan_test.cc step_response_identification_test.cc
  LIBS neurodmc_controller neurodmc_modeling neurodmc_plant)
neurodmc_add_test(neurodmc_steptest_recorder_test
  SOURCES step_test_recorder_test.cc
  LIBS neurodmc_steptest)
neurodmc_add_test(neurodmc_steptest_integration_test
  SOURCES steptest_integration_test.cc
  LIBS neurodmc_config neurodmc_modeling neurodmc_process nlohmann_json::nlohmann_json yaml-cpp
  LABEL integration)
add_dependencies(neurodmc_steptest_integration_test neurodmc-steptest neurodmc-plant
                 neurodmc-experiment)
