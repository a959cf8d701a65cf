# Many hosts: plant and controller in network namespaces of their own (veth, UDPv4 only),
# and discovery through a Fast DDS Discovery Server (fastdds-tools) instead of multicast.
# The namespace tests need root (CAP_SYS_ADMIN) and skip, with the reason, without it.
neurodmc_add_test(neurodmc_network_test
  SOURCES namespaces_test.cc discovery_server_loop_test.cc
  LIBS neurodmc_idl neurodmc_process nlohmann_json::nlohmann_json
  LABEL integration)
add_dependencies(neurodmc_network_test neurodmc-controller neurodmc-plant neurodmc-monitor
                 neurodmc-experiment)
