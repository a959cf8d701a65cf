# neurodmc-steptest: step-test identification over DDS. The set-up, the session between the
# listeners and the main thread, the results, the recorder, the report and the control
# adapter are plain code (tested without DDS); step_test_endpoints is the DDS side; the
# identification itself lives in controller/.
add_library(neurodmc_steptest
  step_test_recorder.cc
  step_test_report.cc
  step_test_setup.cc
  step_test_session.cc
  step_test_results.cc
  step_test_control.cc
  step_test_endpoints.cc
)
neurodmc_expose_headers(neurodmc_steptest FOLDER tools/steptest)
target_link_libraries(neurodmc_steptest
  PUBLIC neurodmc_controller neurodmc_config neurodmc_metrics neurodmc_idl neurodmc_process
         nlohmann_json::nlohmann_json
  PRIVATE spdlog::spdlog)

add_executable(neurodmc-steptest app/steptest_main.cc)
target_link_libraries(neurodmc-steptest PRIVATE neurodmc_steptest neurodmc_config neurodmc_transport)
