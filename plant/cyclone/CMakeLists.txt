# neurodmc-cyclone-plant: the plant process on Eclipse Cyclone DDS (C API, types from idlc on
# the same idl/*.idl), talking to the Fast DDS processes. Built only when Cyclone DDS is
# installed (Debian: cyclonedds-dev cyclonedds-tools); it links no Fast DDS.
find_package(CycloneDDS QUIET)
if(NOT CycloneDDS_FOUND)
  message(STATUS "Cyclone DDS not found: neurodmc-cyclone-plant and its tests are not built "
                 "(install cyclonedds-dev and cyclonedds-tools)")
  return()
endif()
message(STATUS "Cyclone DDS ${CycloneDDS_VERSION}: building neurodmc-cyclone-plant")

# idlc emits C.
enable_language(C)

# idlc writes into this folder's build tree, apart from fastddsgen's build/idl/generated/:
# both name their headers measurement.h. Only the types the plant and its tests use.
idlc_generate(TARGET neurodmc_cyclone_idl FILES
  ${PROJECT_SOURCE_DIR}/idl/measurement.idl
  ${PROJECT_SOURCE_DIR}/idl/disturbance.idl
  ${PROJECT_SOURCE_DIR}/idl/control_action.idl
  ${PROJECT_SOURCE_DIR}/idl/controller_status.idl
  ${PROJECT_SOURCE_DIR}/idl/set_point.idl)

# idlc_generate's INTERFACE library hands its .c files to every target that links it; this
# library compiles them once and passes on only the headers.
add_library(neurodmc_cyclone cyclone_entities.cc cyclone_qos.cc)
target_link_libraries(neurodmc_cyclone PRIVATE neurodmc_cyclone_idl PUBLIC CycloneDDS::ddsc
                      Eigen3::Eigen neurodmc_topics)
neurodmc_expose_headers(neurodmc_cyclone FOLDER plant/cyclone
  HEADERS cyclone_entities.h cyclone_qos.h cyclone_types.h cyclone_wire.h)
target_include_directories(neurodmc_cyclone PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

# The PlantRunner's ports on Cyclone (no Fast DDS).
add_library(neurodmc_cyclone_plant_ports cyclone_plant_ports.cc)
neurodmc_expose_headers(neurodmc_cyclone_plant_ports FOLDER plant/cyclone HEADERS cyclone_plant_ports.h)
target_link_libraries(neurodmc_cyclone_plant_ports PUBLIC neurodmc_cyclone neurodmc_plant_runner)

add_executable(neurodmc-cyclone-plant cyclone_plant_main.cc)
target_link_libraries(neurodmc-cyclone-plant PRIVATE neurodmc_cyclone_plant_ports
                      neurodmc_plant_app nlohmann_json::nlohmann_json)
