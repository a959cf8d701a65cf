# neurodmc-launch's plan and supervisor, the supervisor with stand-in processes (sh).
neurodmc_add_test(neurodmc_launch_test
  SOURCES launch_plan_test.cc launch_supervisor_test.cc ise_summary_test.cc
  LIBS neurodmc_launch)
