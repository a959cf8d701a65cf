# The external example plant (tools/examples/mixing_tank) against neurodmc-controller. The
# example is its own CMake project, so a fixture installs the IDL into the build tree and
# builds the example there (FIXTURES_SETUP); the test needs it (FIXTURES_REQUIRED). Both
# are labelled integration, so the sanitizer run leaves them out; the build runs beside the
# unit tests, the real-time test beside one other (lock neurodmc_realtime, tests/CMakeLists.txt).
set(mixing_tank_prefix ${CMAKE_BINARY_DIR}/tests/examples/install)
set(mixing_tank_build ${CMAKE_BINARY_DIR}/tests/examples/mixing_tank)
add_test(NAME mixing_tank_example_build
  COMMAND ${CMAKE_COMMAND}
          -DNEURODMC_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DNEURODMC_BINARY_DIR=${CMAKE_BINARY_DIR}
          -DPREFIX=${mixing_tank_prefix} -DEXAMPLE_BUILD_DIR=${mixing_tank_build}
          -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          -DCXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/build_example.cmake)
set_tests_properties(mixing_tank_example_build PROPERTIES
  FIXTURES_SETUP mixing_tank_example LABELS integration TIMEOUT 600)

add_executable(neurodmc_mixing_tank_example_test mixing_tank_example_test.cc)
target_link_libraries(neurodmc_mixing_tank_example_test PRIVATE
  neurodmc_process nlohmann_json::nlohmann_json neurodmc_crash_report GTest::gtest_main)
target_include_directories(neurodmc_mixing_tank_example_test PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(neurodmc_mixing_tank_example_test PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_compile_definitions(neurodmc_mixing_tank_example_test PRIVATE
  NEURODMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" NEURODMC_BINARY_DIR="${CMAKE_BINARY_DIR}"
  MIXING_TANK_PLANT="${mixing_tank_build}/mixing-tank-plant")
add_dependencies(neurodmc_mixing_tank_example_test neurodmc-controller neurodmc-keystore)
# One ctest test for the whole binary (its few cases run one after the other).
add_test(NAME mixing_tank_example COMMAND neurodmc_mixing_tank_example_test)
set_tests_properties(mixing_tank_example PROPERTIES
  FIXTURES_REQUIRED mixing_tank_example LABELS integration RESOURCE_LOCK neurodmc_realtime TIMEOUT 300
  ENVIRONMENT "NEURODMC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
