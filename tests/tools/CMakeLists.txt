# tools/metrics, tools/launch; tools/process (its support here, the child process in
# process/).
add_subdirectory(metrics)
add_subdirectory(launch)
neurodmc_add_test(neurodmc_process_support_test
  SOURCES process/process_support_test.cc
  LIBS neurodmc_process)
neurodmc_add_test(neurodmc_config_test
  SOURCES config_test.cc key_schema_test.cc file_schemas_test.cc
  LIBS neurodmc_config)
neurodmc_add_test(neurodmc_experiment_test
  SOURCES paper_claims_test.cc parallel_jobs_test.cc experiment_catalog_test.cc
  LIBS neurodmc_experiment)
# The defaults over 150 cycles, and the learning supervisor in the in-process loop
# (Wood-Berry at η = 1 and at the default η): long numerical runs.
neurodmc_add_test(neurodmc_learner_defaults_test
  SOURCES learner_defaults_test.cc
  LIBS neurodmc_experiment LABEL numeric)
neurodmc_add_test(neurodmc_supervised_learning_test
  SOURCES supervised_learning_test.cc
  LIBS neurodmc_experiment LABEL numeric)
neurodmc_add_test(neurodmc_experiment_cli_test
  SOURCES experiment_cli_test.cc
  LIBS nlohmann_json::nlohmann_json LABEL numeric)
add_dependencies(neurodmc_experiment_cli_test neurodmc-experiment)
add_subdirectory(modeling)
add_subdirectory(process)
neurodmc_add_test(neurodmc_config_cli_test
  SOURCES config_cli_test.cc
  LABEL integration PARALLEL "ConfigCliTest.*")
add_dependencies(neurodmc_config_cli_test neurodmc-plant neurodmc-controller neurodmc-monitor
  neurodmc-launch neurodmc-experiment neurodmc-steptest)
