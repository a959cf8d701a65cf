# The controller process: a thin shell around the core (ControllerNode + adapters).
add_library(neurodmc_controller_app controller_node.cc control_adapter.cc)
target_include_directories(neurodmc_controller_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(neurodmc_controller_app PUBLIC neurodmc_controller neurodmc_idl)

add_executable(neurodmc-controller controller_main.cc)
target_link_libraries(neurodmc-controller PRIVATE neurodmc_controller_app neurodmc_transport)
