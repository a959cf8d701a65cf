# neurodmc-keystore: the library (keys, certificates, S/MIME, the enclave check) without
# DDS; the files as Fast DDS takes them (participants in this process); the binary's
# commands and exit codes.
neurodmc_add_test(neurodmc_keystore_test
  SOURCES roles_test.cc keystore_test.cc enclave_check_test.cc handshake_order_test.cc
  LIBS neurodmc_keystore neurodmc_topics)

neurodmc_add_test(neurodmc_keystore_dds_test
  SOURCES keystore_dds_test.cc
  LIBS neurodmc_keystore neurodmc_idl)

# Starts the binary (short runs, no DDS, no clock in the verdict).
neurodmc_add_test(neurodmc_keystore_cli_test
  SOURCES keystore_cli_test.cc
  LIBS neurodmc_keystore
  LABEL integration
  PARALLEL "KeystoreCliTest.*")
add_dependencies(neurodmc_keystore_cli_test neurodmc-keystore)
