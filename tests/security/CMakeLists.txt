# The loop under DDS Security (tools/keystore): real processes, each with an identity of a
# keystore made for the test. The packet captures run tcpdump on loopback (root).
neurodmc_add_test(neurodmc_security_test
  SOURCES secured_loop_test.cc identity_test.cc
  LIBS neurodmc_idl neurodmc_process neurodmc_transport neurodmc_keystore SQLite::SQLite3
       nlohmann_json::nlohmann_json
  LABEL integration
  PARALLEL "SecuredLoopTest.*:IdentityTest.*")
add_dependencies(neurodmc_security_test neurodmc-keystore neurodmc-controller neurodmc-plant
                 neurodmc-monitor neurodmc-experiment)
