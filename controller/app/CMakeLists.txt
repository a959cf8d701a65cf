# The controller process in three layers. The application (routing, clock, checkpoints,
# loop building) knows no DDS type: it does not link neurodmc_idl, so a wire header there
# fails to compile. The DDS adapter implements its port; the main wires the two.
add_library(neurodmc_controller_app clocked_mailbox.cc loop_instance.cc controller_application.cc
  loop_spec.cc loop_builder.cc controller_checkpoint.cc silence_watch.cc takeover_watch.cc)
neurodmc_expose_headers(neurodmc_controller_app FOLDER controller/app
  HEADERS clocked_mailbox.h loop_instance.h controller_application.h controller_port.h loop_spec.h
          loop_command.h loop_report.h silence_watch.h takeover_watch.h other_controller_status.h
          loop_builder.h controller_checkpoint.h)
target_link_libraries(neurodmc_controller_app PUBLIC neurodmc_controller neurodmc_config
                      neurodmc_process spdlog::spdlog)

add_library(neurodmc_controller_dds control_adapter.cc dds_controller_port.cc)
neurodmc_expose_headers(neurodmc_controller_dds FOLDER controller/app
  HEADERS control_adapter.h dds_controller_port.h)
target_link_libraries(neurodmc_controller_dds PUBLIC neurodmc_controller_app neurodmc_idl
                      spdlog::spdlog)

add_executable(neurodmc-controller controller_main.cc)
target_link_libraries(neurodmc-controller PRIVATE neurodmc_controller_dds neurodmc_transport)
