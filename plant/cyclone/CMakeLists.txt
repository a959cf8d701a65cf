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
add_library(neurodmc_cyclone cyclone_entities.cc cyclone_qos.cc cyclone_security.cc)
target_link_libraries(neurodmc_cyclone PRIVATE neurodmc_cyclone_idl neurodmc_keystore
                      PUBLIC CycloneDDS::ddsc Eigen3::Eigen neurodmc_topics)
neurodmc_expose_headers(neurodmc_cyclone FOLDER plant/cyclone
  HEADERS cyclone_entities.h cyclone_qos.h cyclone_security.h cyclone_types.h cyclone_wire.h)

# DDS Security: Cyclone dlopens its plugins by the paths in the participant's QoS. Debian
# keeps them in the package's private library folder, off dlopen's search path, so they are
# named by their full paths, taken from the imported targets of Cyclone's CMake package.
# Without them --security is refused at run time.
if(TARGET CycloneDDS::dds_security_auth AND TARGET CycloneDDS::dds_security_ac
   AND TARGET CycloneDDS::dds_security_crypto)
  set_property(SOURCE cyclone_security.cc APPEND PROPERTY COMPILE_DEFINITIONS
    "NEURODMC_CYCLONE_SECURITY_AUTH=\"$<TARGET_FILE:CycloneDDS::dds_security_auth>\""
    "NEURODMC_CYCLONE_SECURITY_AC=\"$<TARGET_FILE:CycloneDDS::dds_security_ac>\""
    "NEURODMC_CYCLONE_SECURITY_CRYPTO=\"$<TARGET_FILE:CycloneDDS::dds_security_crypto>\"")
  # The definitions differ per file, so it stays out of the unity source.
  set_property(SOURCE cyclone_security.cc PROPERTY SKIP_UNITY_BUILD_INCLUSION ON)
else()
  message(STATUS "Cyclone DDS has no DDS Security plugins: neurodmc-cyclone-plant --security "
                 "will be refused")
endif()
target_include_directories(neurodmc_cyclone PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

# The PlantRunner's ports on Cyclone (no Fast DDS).
add_library(neurodmc_cyclone_plant_ports cyclone_plant_ports.cc)
neurodmc_expose_headers(neurodmc_cyclone_plant_ports FOLDER plant/cyclone HEADERS cyclone_plant_ports.h)
target_link_libraries(neurodmc_cyclone_plant_ports PUBLIC neurodmc_cyclone neurodmc_plant_runner)

add_executable(neurodmc-cyclone-plant cyclone_plant_main.cc)
target_link_libraries(neurodmc-cyclone-plant PRIVATE neurodmc_cyclone_plant_ports
                      neurodmc_plant_app nlohmann_json::nlohmann_json)
