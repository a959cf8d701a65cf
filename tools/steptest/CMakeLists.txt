# neurodmc-steptest: step-test identification over DDS. The recorder and the report are
# plain code (tested without DDS); the identification itself lives in controller/.
add_library(neurodmc_steptest step_test_recorder.cc step_test_report.cc)
neurodmc_expose_headers(neurodmc_steptest FOLDER tools/steptest)
target_link_libraries(neurodmc_steptest PUBLIC neurodmc_controller neurodmc_metrics
                      nlohmann_json::nlohmann_json)

add_executable(neurodmc-steptest app/steptest_main.cc)
target_link_libraries(neurodmc-steptest PRIVATE neurodmc_steptest neurodmc_config neurodmc_transport)
