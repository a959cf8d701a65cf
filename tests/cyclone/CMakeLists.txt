# The Cyclone DDS plant with the Fast DDS controller. Only when plant/cyclone found Cyclone.
if(NOT TARGET neurodmc-cyclone-plant)
  message(STATUS "Cyclone DDS not found: the Cyclone interoperability tests are not added")
  return()
endif()
neurodmc_add_test(neurodmc_cyclone_test
  SOURCES cyclone_plant_test.cc cyclone_control_reader_test.cc
  LIBS neurodmc_cyclone neurodmc_config neurodmc_process nlohmann_json::nlohmann_json
  LABEL integration
  PARALLEL "CyclonePlantTest.Lockstep*:CyclonePlantTest.Secured*:CyclonePlantTest.*Enclave*:CyclonePlantTest.Unknown*:CyclonePlantTest.NoController*")
add_dependencies(neurodmc_cyclone_test neurodmc-cyclone-plant neurodmc-controller neurodmc-monitor
                 neurodmc-experiment)
# The secured loop's keystore (tools/keystore).
if(TARGET neurodmc-keystore)
  add_dependencies(neurodmc_cyclone_test neurodmc-keystore)
endif()

# The Cyclone ports against a fake controller in this process (no other process).
neurodmc_add_test(neurodmc_cyclone_ports_test
  SOURCES cyclone_plant_ports_test.cc
  LIBS neurodmc_cyclone_plant_ports)
