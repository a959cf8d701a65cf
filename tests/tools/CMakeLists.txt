neurodmc_add_test(neurodmc_config_test
  SOURCES config_test.cc
  LIBS neurodmc_config)
neurodmc_add_test(neurodmc_experiment_test
  SOURCES paper_claims_test.cc
  LIBS neurodmc_experiment)
