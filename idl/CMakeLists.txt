# The wire contract: the IDL types (compiled by fastddsgen at build time, into the build
# tree; the generated code is never committed), the QoS profiles, and the typed RAII layer
# over participant, writer and reader (namespace neurodmc::dds) that every process uses.
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

# One concept per file; all of them go through one fastddsgen run (one JVM start).
set(neurodmc_idl_names
  measurement
  disturbance
  control_action
  controller_status
  set_point
  operator_command
)

set(neurodmc_idl_generated_dir ${CMAKE_BINARY_DIR}/idl/generated)
file(MAKE_DIRECTORY ${neurodmc_idl_generated_dir})  # fastddsgen -d needs an existing folder

set(neurodmc_idl_files)
set(neurodmc_idl_outputs)
set(neurodmc_idl_sources)
foreach(name IN LISTS neurodmc_idl_names)
  list(APPEND neurodmc_idl_files ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
  list(APPEND neurodmc_idl_sources
    ${neurodmc_idl_generated_dir}/${name}.cxx
    ${neurodmc_idl_generated_dir}/${name}PubSubTypes.cxx)
  list(APPEND neurodmc_idl_outputs
    ${neurodmc_idl_generated_dir}/${name}.h
    ${neurodmc_idl_generated_dir}/${name}PubSubTypes.h)
endforeach()
list(APPEND neurodmc_idl_outputs ${neurodmc_idl_sources})

# -t: fastddsgen's temporary files go into the build tree (the default /tmp/<name>.idl.cc
# collides between parallel builds). No -typeros2: types keep their plain names.
add_custom_command(
  OUTPUT ${neurodmc_idl_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${neurodmc_idl_generated_dir}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -t ${neurodmc_idl_generated_dir}
          -d ${neurodmc_idl_generated_dir} ${neurodmc_idl_files}
  DEPENDS ${neurodmc_idl_files}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "fastddsgen: generating the neurodmc wire types"
  VERBATIM)

# The topic names alone, without Fast DDS: a peer on another vendor's DDS (plant/cyclone)
# names the same topics.
add_library(neurodmc_topics INTERFACE)
neurodmc_expose_headers(neurodmc_topics FOLDER idl HEADERS topics.h)

add_library(neurodmc_idl
  ${neurodmc_idl_sources}
  participant.cc
  participant_id.cc
  qos.cc
  security_files.cc
  typed_reader.cc
  typed_writer.cc
)
neurodmc_expose_headers(neurodmc_idl FOLDER idl
  HEADERS participant.h participant_id.h qos.h security_files.h typed_reader.h typed_writer.h types.h wire_vector.h
          wire_loop_id.h writer_id.h learning_warnings.h cv_states.h guarded_type_support.h)
target_include_directories(neurodmc_idl PUBLIC $<BUILD_INTERFACE:${neurodmc_idl_generated_dir}>)
target_link_libraries(neurodmc_idl PUBLIC fastrtps fastcdr neurodmc_topics Eigen3::Eigen)

# The QoS profiles ship with the build: a copy beside the binaries' folders (build/idl/),
# which FindQosProfileFile() looks for relative to the running binary, then by the compiled-in
# paths of that copy and of the source.
set(neurodmc_qos_build_file ${CMAKE_BINARY_DIR}/idl/neurodmc_qos.xml)
configure_file(neurodmc_qos.xml ${neurodmc_qos_build_file} COPYONLY)
target_compile_definitions(neurodmc_idl PRIVATE
  NEURODMC_QOS_BUILD_FILE="${neurodmc_qos_build_file}"
  NEURODMC_QOS_SOURCE_FILE="${CMAKE_CURRENT_SOURCE_DIR}/neurodmc_qos.xml")

# Install the contract for processes built outside this project (tools/examples/): the IDL
# files and the QoS profiles to share/neurodmc/idl, and a package file, so that
# find_package(neurodmcIdl) gives neurodmcIdl_IDL_FILES, neurodmcIdl_IDL_DIR and
# neurodmcIdl_QOS_FILE. `cmake --install <build> --component neurodmc_idl` installs only these.
include(CMakePackageConfigHelpers)
set(neurodmc_idl_install_dir share/neurodmc/idl)
set(neurodmc_idl_config_install_dir share/cmake/neurodmcIdl)
install(FILES ${neurodmc_idl_files} neurodmc_qos.xml
        DESTINATION ${neurodmc_idl_install_dir} COMPONENT neurodmc_idl)
list(JOIN neurodmc_idl_names " " neurodmc_idl_names_text)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/neurodmcIdlConfig.cmake @ONLY CONTENT [[
# neurodmcIdl @PROJECT_VERSION@: the neurodmc wire contract (IDL files, Fast DDS QoS profiles).
# Compile the IDL with fastddsgen (-replace -t <dir> -d <dir>, no -typeros2) and load the
# profiles with DomainParticipantFactory::load_XML_profiles_file(neurodmcIdl_QOS_FILE).
get_filename_component(neurodmcIdl_IDL_DIR
  "${CMAKE_CURRENT_LIST_DIR}/../../../@neurodmc_idl_install_dir@" ABSOLUTE)
set(neurodmcIdl_IDL_FILES)
foreach(_neurodmc_idl_name @neurodmc_idl_names_text@)
  list(APPEND neurodmcIdl_IDL_FILES "${neurodmcIdl_IDL_DIR}/${_neurodmc_idl_name}.idl")
endforeach()
unset(_neurodmc_idl_name)
set(neurodmcIdl_QOS_FILE "${neurodmcIdl_IDL_DIR}/neurodmc_qos.xml")
]])
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/neurodmcIdlConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/neurodmcIdlConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/neurodmcIdlConfigVersion.cmake
        DESTINATION ${neurodmc_idl_config_install_dir} COMPONENT neurodmc_idl)
