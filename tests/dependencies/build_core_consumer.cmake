# Installs the core libraries into a folder of the build tree, then configures, builds and runs
# tests/dependencies/core_consumer against them as a project of its own would.
#   cmake -DNEURODMC_SOURCE_DIR=... -DNEURODMC_BINARY_DIR=... -DPREFIX=... -DCONSUMER_BUILD_DIR=...
#         -DGENERATOR=... -DCXX_COMPILER=... [-DCXX_LAUNCHER=...] -P build_core_consumer.cmake
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${what} failed (${result}):\n${output}")
  endif()
  set(last_output "${output}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${PREFIX})
run("installing the core" ${CMAKE_COMMAND} --install ${NEURODMC_BINARY_DIR} --prefix ${PREFIX}
    --component neurodmc_core)
set(configure ${CMAKE_COMMAND} -S ${NEURODMC_SOURCE_DIR}/tests/dependencies/core_consumer
    -B ${CONSUMER_BUILD_DIR} -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
if(CXX_LAUNCHER)
  list(APPEND configure -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_LAUNCHER})
endif()
run("configuring the consumer" ${configure})
run("building the consumer" ${CMAKE_COMMAND} --build ${CONSUMER_BUILD_DIR})
run("running the consumer" ${CONSUMER_BUILD_DIR}/neurodmc-core-consumer)
message(STATUS "${last_output}")
