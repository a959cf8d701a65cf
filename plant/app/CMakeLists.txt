# The plant side of a loop. The runner (the loop of every plant-side process: set points,
# the handshake, pacing, late controls, ISE) and the control hold are transport-free; the
# simulated source reads the plant's part of the scenario (never the controller's); the
# Fast DDS ports are the one part that talks DDS. None of them links the controller or the
# learner (tests/dependencies checks it).
add_library(neurodmc_plant_runner control_hold.cc control_mailbox.cc control_faults.cc
            plant_runner.cc run_clock.cc)
neurodmc_expose_headers(neurodmc_plant_runner FOLDER plant/app
  HEADERS control_hold.h control_mailbox.h control_faults.h plant_runner.h plant_ports.h
          plant_sample.h
          sample_source.h run_clock.h)
target_link_libraries(neurodmc_plant_runner PUBLIC neurodmc_plant neurodmc_metrics
                      neurodmc_process spdlog::spdlog)

add_library(neurodmc_plant_app run_schedule.cc plant_run_options.cc plant_setup.cc
            simulated_plant_source.cc sensor_faults.cc)
neurodmc_expose_headers(neurodmc_plant_app FOLDER plant/app
  HEADERS run_schedule.h plant_run_options.h plant_setup.h simulated_plant_source.h
          measurement_noise.h sensor_faults.h)
target_link_libraries(neurodmc_plant_app PUBLIC neurodmc_plant_runner neurodmc_plant_config
                      neurodmc_process)

add_library(neurodmc_plant_dds sample_writers.cc fast_dds_plant_ports.cc)
neurodmc_expose_headers(neurodmc_plant_dds FOLDER plant/app
  HEADERS sample_writers.h fast_dds_plant_ports.h answering_controllers.h)
target_link_libraries(neurodmc_plant_dds PUBLIC neurodmc_plant_runner neurodmc_idl PRIVATE spdlog::spdlog)

add_executable(neurodmc-plant plant_main.cc)
target_link_libraries(neurodmc-plant PRIVATE neurodmc_plant_app neurodmc_plant_dds
                      neurodmc_transport nlohmann_json::nlohmann_json)
