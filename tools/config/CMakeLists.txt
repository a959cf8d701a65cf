add_library(neurodmc_config config_node.cc plant_file.cc operating_point.cc scenario.cc)
target_include_directories(neurodmc_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(neurodmc_config PUBLIC neurodmc_controller neurodmc_plant neurodmc_learner
                      yaml-cpp)
