# The controller process: a thin shell around the core (ControllerNode + adapters).
add_library(neurodmc_controller_app controller_node.cc clocked_inputs.cc control_adapter.cc
  loop_instance.cc)
neurodmc_expose_headers(neurodmc_controller_app FOLDER controller/app)
target_link_libraries(neurodmc_controller_app PUBLIC neurodmc_controller neurodmc_idl spdlog::spdlog)

add_executable(neurodmc-controller controller_main.cc)
target_link_libraries(neurodmc-controller PRIVATE neurodmc_controller_app neurodmc_config
                      neurodmc_transport)
