# The monitor's web page in a real browser: Debian's chromium (headless) through
# chromium-driver and python3-selenium, against a lockstep loop (tests/hmi/hmi_loop.py).
# Release tree only, like the Python module's suite. It holds the real-time lock: a browser,
# a lockstep loop and the monitor together would crowd a real-time test's 2 cores.
if(NEURODMC_SANITIZE OR NEURODMC_THREAD_SANITIZE)
  return()
endif()
find_program(NEURODMC_CHROMIUM chromium)
find_program(NEURODMC_CHROMEDRIVER chromedriver)
find_program(NEURODMC_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT NEURODMC_CHROMIUM OR NOT NEURODMC_CHROMEDRIVER OR NOT NEURODMC_SYSTEM_PYTHON3)
  message(WARNING "chromium, chromium-driver or python3 missing: the browser tests of the "
                  "monitor's web page are not registered (tools/test installs them)")
  return()
endif()
add_test(NAME neurodmc_hmi_browser_test
  COMMAND ${NEURODMC_SYSTEM_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(neurodmc_hmi_browser_test PROPERTIES LABELS integration
  RESOURCE_LOCK neurodmc_realtime TIMEOUT 600
  ENVIRONMENT "NEURODMC_SOURCE_DIR=${PROJECT_SOURCE_DIR};NEURODMC_BINARY_DIR=${CMAKE_BINARY_DIR};NEURODMC_HMI_SCREENSHOTS=${CMAKE_BINARY_DIR}/tests/hmi/screenshots")
