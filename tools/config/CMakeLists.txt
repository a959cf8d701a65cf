# The configuration, in two libraries so that a plant links neither the controller nor the
# learner: the plant's part (YAML nodes, plant files, the plant's part of a scenario), and the
# whole scenario (operating point, model, DMC tuning, learner) on top of it.
add_library(neurodmc_plant_config config_node.cc key_schema.cc file_schemas.cc plant_file.cc
  plant_scenario.cc)
neurodmc_expose_headers(neurodmc_plant_config FOLDER tools/config
  HEADERS config_node.h key_schema.h file_schemas.h plant_file.h plant_scenario.h)
target_link_libraries(neurodmc_plant_config PUBLIC neurodmc_plant neurodmc_common yaml-cpp)

add_library(neurodmc_config operating_point_reader.cc limits_reader.cc bad_values_reader.cc
  scenario.cc)
neurodmc_expose_headers(neurodmc_config FOLDER tools/config
  HEADERS operating_point_reader.h limits_reader.h bad_values_reader.h scenario.h)
target_link_libraries(neurodmc_config PUBLIC neurodmc_plant_config neurodmc_controller
                      neurodmc_learner PRIVATE neurodmc_modeling)

add_executable(neurodmc-config-keys key_reference_main.cc)
target_link_libraries(neurodmc-config-keys PRIVATE neurodmc_plant_config neurodmc_process CLI11::CLI11)
