find_package(GTest REQUIRED)
include(GoogleTest)

# The code under test is compiled for speed, the tests' own code for compile time: the
# libraries keep -O2 (Release) or -O1 (sanitizers), the test files take -O1 or -O0. On one
# combined test file that was 31 s against 23 s (Release), 50 s against 29 s (ASan).
# GCC 12's maybe-uninitialized warns falsely inside Eigen's copies at -O1; the libraries
# keep it.
if(NEURODMC_SANITIZE)
  add_compile_options(-O0)
elseif(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O1 $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
endif()

# Support code every test binary may link: a malloc counter that proves a step
# allocates nothing.
add_library(neurodmc_test_support STATIC support/malloc_counter.cc)
target_include_directories(neurodmc_test_support PUBLIC ${PROJECT_SOURCE_DIR})
# Linked into every test binary as an object (so that its static initializer is kept): a
# crash prints the crashing thread's stack.
add_library(neurodmc_crash_report OBJECT support/crash_report.cc)
target_include_directories(neurodmc_crash_report PRIVATE ${PROJECT_SOURCE_DIR})

# neurodmc_add_test(name SOURCES a.cc b.cc LIBS lib1 lib2 [LABEL integration]
#                   [PARALLEL gtest-filter]): one test binary. Tests labelled integration start
# real processes; the sanitizer run leaves them out. Those whose verdict reads a clock (real
# time, pacing, network namespaces) hold the lock neurodmc_realtime: one at a time, so that
# two real-time loops never compete for 2 cores, but each beside one other test (a lockstep
# loop is about two busy processes: the load the real-time paths must hold under).
# PARALLEL names the integration tests whose verdict reads no clock (lockstep runs, exit
# codes): they take no lock. Every test runs on DDS domains of its own
# (tests/support/test_domain.h).
# LABEL numeric: long numerical claims (150 cycles of learning, the experiment CLI's whole
# run). They check numbers, not memory: they run in the Release tree only, where they take
# a tenth of the CPU they took under ASan (470 CPU-s there, CI's longest phase).
function(neurodmc_add_test name)
  cmake_parse_arguments(ARG "" "LABEL;PARALLEL" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} neurodmc_crash_report GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  # ENABLE_EXPORTS (-rdynamic): a crash report names our functions, not only offsets.
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests
    ENABLE_EXPORTS ON)
  target_compile_definitions(${name} PRIVATE
    NEURODMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" NEURODMC_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set(environment "NEURODMC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(ARG_LABEL STREQUAL "numeric")
    if(NEURODMC_SANITIZE OR NEURODMC_THREAD_SANITIZE)
      set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL TRUE)
    else()
      gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
        PROPERTIES ENVIRONMENT "${environment}" LABELS numeric)
    endif()
  elseif(NOT ARG_LABEL STREQUAL "integration")
    set_property(GLOBAL APPEND PROPERTY NEURODMC_UNIT_TEST_TARGETS ${name})
    if(NOT NEURODMC_RELEASE_UNIT_TESTS AND NOT NEURODMC_SANITIZE)
      set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL TRUE)
      return()
    endif()
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
      PROPERTIES ENVIRONMENT "${environment}" LABELS ${ARG_LABEL})
  elseif(NEURODMC_SANITIZE)
    # The sanitizer tree builds only the unit tests (tools/test --sanitize): an integration
    # test registered there would be a binary never built.
    return()
  elseif(ARG_PARALLEL)
    # lockstep: no clock in the verdict, so they hold under a sanitizer's slowdown too
    # (tools/test --threads runs them under ThreadSanitizer). One label, integration-lockstep,
    # that both `-L integration` and `-L lockstep` select (ctest's -L is a regular
    # expression): gtest_discover_tests passes a list of labels on as separate words, and
    # set_tests_properties then took the second for a property's name (no test had it).
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST TEST_FILTER "${ARG_PARALLEL}"
      PROPERTIES ENVIRONMENT "${environment}" LABELS ${ARG_LABEL}-lockstep)
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST TEST_FILTER "-${ARG_PARALLEL}"
      PROPERTIES ENVIRONMENT "${environment}" LABELS ${ARG_LABEL} RESOURCE_LOCK neurodmc_realtime)
  else()
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
      PROPERTIES ENVIRONMENT "${environment}" LABELS ${ARG_LABEL} RESOURCE_LOCK neurodmc_realtime)
  endif()
endfunction()

neurodmc_add_test(neurodmc_support_test SOURCES support/malloc_counter_test.cc support/test_domain_test.cc
  support/crash_report_test.cc
  LIBS neurodmc_test_support Eigen3::Eigen)

add_subdirectory(plant)
add_subdirectory(learner)
add_subdirectory(controller)
add_subdirectory(tools)
add_subdirectory(idl)
add_subdirectory(integration)
add_subdirectory(monitor)
add_subdirectory(bench)
add_subdirectory(steptest)
add_subdirectory(replay)
add_subdirectory(relay)
add_subdirectory(plant_benchmark)
add_subdirectory(keystore)
add_subdirectory(cyclone)
add_subdirectory(network)
add_subdirectory(security)
add_subdirectory(examples)
add_subdirectory(dependencies)
add_subdirectory(python)
add_subdirectory(hmi)
if(NEURODMC_FUZZ)
  add_subdirectory(fuzz)
endif()

# Every unit-test binary and what it runs: the sanitizer pass of tools/test builds only these.
get_property(unit_test_targets GLOBAL PROPERTY NEURODMC_UNIT_TEST_TARGETS)
add_custom_target(neurodmc_unit_tests)
add_dependencies(neurodmc_unit_tests ${unit_test_targets})
