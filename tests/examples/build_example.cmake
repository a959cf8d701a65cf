# The fixture of the example tests, run by ctest: installs the main project's wire contract
# into a folder of the build tree, then configures and builds tools/examples/mixing_tank
# there as its own project, the way a user would build a plant against an installed neurodmc.
#   cmake -DNEURODMC_SOURCE_DIR=... -DNEURODMC_BINARY_DIR=... -DPREFIX=... -DEXAMPLE_BUILD_DIR=...
#         -DGENERATOR=... -DCXX_COMPILER=... [-DCXX_LAUNCHER=...] -P build_example.cmake
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${what} failed (${result}):\n${output}")
  endif()
endfunction()

run("installing the IDL" ${CMAKE_COMMAND} --install ${NEURODMC_BINARY_DIR} --prefix ${PREFIX}
    --component neurodmc_idl)
set(configure ${CMAKE_COMMAND} -S ${NEURODMC_SOURCE_DIR}/tools/examples/mixing_tank
    -B ${EXAMPLE_BUILD_DIR} -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
if(CXX_LAUNCHER)
  list(APPEND configure -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_LAUNCHER})
endif()
run("configuring the example" ${configure})
run("building the example" ${CMAKE_COMMAND} --build ${EXAMPLE_BUILD_DIR})
message(STATUS "built ${EXAMPLE_BUILD_DIR}/mixing-tank-plant against ${PREFIX}")
