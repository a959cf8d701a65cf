# The Python module's pytest suite: its numbers against neurodmc-experiment's summary.json for
# the same scenario and cycles, and the small bindings against known values. Release tree
# only (the module is not built under a sanitizer); no clock in its verdicts, so no lock.
if(NOT NEURODMC_PYTHON_EXECUTABLE)
  return()
endif()
add_test(NAME neurodmc_python_test
  COMMAND ${NEURODMC_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(neurodmc_python_test PROPERTIES LABELS integration
  ENVIRONMENT "PYTHONPATH=${NEURODMC_PYTHON_MODULE_DIR};NEURODMC_SOURCE_DIR=${PROJECT_SOURCE_DIR};NEURODMC_BINARY_DIR=${CMAKE_BINARY_DIR}")
