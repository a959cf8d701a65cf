# An external plant for neurodmc, built as its own project against the installed wire
# contract (IDL + QoS profiles), as a user of neurodmc would build one:
#
#   cmake --install <neurodmc build> --prefix <prefix> --component neurodmc_idl
#   cmake -S tools/examples/mixing_tank -B <build> -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build <build>
cmake_minimum_required(VERSION 3.22)
project(neurodmc_mixing_tank_example VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(neurodmcIdl 0.1 REQUIRED)  # neurodmcIdl_IDL_FILES, neurodmcIdl_QOS_FILE
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(CLI11 REQUIRED)
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

# The wire types, generated from the installed IDL into this build tree. We need four of
# the six: the plant writes Measurement, Disturbance and SetPoint and reads ControlAction.
set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${generated_dir})  # fastddsgen -d needs an existing folder
set(idl_files)
set(generated_sources)
set(generated_headers)
foreach(name measurement disturbance set_point control_action)
  set(idl ${neurodmcIdl_IDL_DIR}/${name}.idl)
  if(NOT EXISTS ${idl})
    message(FATAL_ERROR "the installed neurodmc contract has no ${name}.idl in ${neurodmcIdl_IDL_DIR}")
  endif()
  list(APPEND idl_files ${idl})
  list(APPEND generated_sources ${generated_dir}/${name}.cxx ${generated_dir}/${name}PubSubTypes.cxx)
  list(APPEND generated_headers ${generated_dir}/${name}.h ${generated_dir}/${name}PubSubTypes.h)
endforeach()
# -t: temporary files in the build tree (the default /tmp/<name>.idl.cc collides between
# parallel builds). No -typeros2: the types must keep their plain names.
add_custom_command(
  OUTPUT ${generated_sources} ${generated_headers}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -t ${generated_dir} -d ${generated_dir} ${idl_files}
  DEPENDS ${idl_files}
  COMMENT "fastddsgen: the neurodmc wire types"
  VERBATIM)

add_executable(mixing-tank-plant
  mixing_tank_main.cc
  mixing_tank.cc
  cold_feed_pattern.cc
  control_hold.cc
  loop_record.cc
  tank_endpoints.cc
  tank_options.cc
  tank_run.cc
  ${generated_sources})
target_include_directories(mixing-tank-plant PRIVATE ${generated_dir} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mixing-tank-plant PRIVATE fastrtps fastcdr CLI11::CLI11)
target_compile_options(mixing-tank-plant PRIVATE -Wall -Wextra -Werror)
target_compile_definitions(mixing-tank-plant PRIVATE
  MIXING_TANK_DEFAULT_QOS_FILE="${neurodmcIdl_QOS_FILE}")
