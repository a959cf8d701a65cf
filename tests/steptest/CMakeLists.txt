# neurodmc-steptest: the plan and the identification against analytic truths (unit), and
# the tool over DDS against the lockstep plants (integration).
neurodmc_add_test(neurodmc_steptest_test
  SOURCES step_test_plan_test.cc step_response_identification_test.cc
  LIBS neurodmc_controller)
neurodmc_add_test(neurodmc_steptest_recorder_test
  SOURCES step_test_recorder_test.cc
  LIBS neurodmc_steptest)
