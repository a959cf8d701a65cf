# A measurement writer in a process of its own: the liveliness test kills it with -9.
add_executable(neurodmc_idl_test_writer test_writer_main.cc)
target_link_libraries(neurodmc_idl_test_writer PRIVATE neurodmc_idl)
target_include_directories(neurodmc_idl_test_writer PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(neurodmc_idl_test_writer PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

neurodmc_add_test(neurodmc_idl_test
  SOURCES types_test.cc qos_test.cc participant_test.cc participant_id_test.cc
          typed_writer_reader_test.cc writer_id_test.cc
  LIBS neurodmc_idl neurodmc_test_support)
add_dependencies(neurodmc_idl_test neurodmc_idl_test_writer)
target_compile_definitions(neurodmc_idl_test PRIVATE
  NEURODMC_IDL_TEST_WRITER="$<TARGET_FILE:neurodmc_idl_test_writer>")
neurodmc_add_test(neurodmc_discovery_server_test SOURCES discovery_server_test.cc LIBS neurodmc_idl neurodmc_process LABEL integration)
