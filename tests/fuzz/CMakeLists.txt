# libFuzzer targets on every input path from outside (tools/test --sanitize builds them in
# the Clang ASan + UBSan tree, with NEURODMC_FUZZ): the wire into the controller and into
# the plant, and the files a user hands over. Each is a ctest (label fuzz) that runs a
# bounded number of inputs, from the committed corpus (corpus/<name>) and a fixed seed, and
# fails on a crash, a sanitizer report, a broken invariant (fuzz_check.h), a hang (-timeout)
# or a run out of memory (-rss_limit_mb, -malloc_limit_mb). New inputs it finds go to the
# build tree, not the corpus: `tests/fuzz/run_fuzzer --keep` shows how to add them.
#
# neurodmc_add_fuzzer(name RUNS n [MAX_LEN bytes] SOURCES ... LIBS ...)
function(neurodmc_add_fuzzer name)
  cmake_parse_arguments(ARG "" "RUNS;MAX_LEN" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_MAX_LEN)
    set(ARG_MAX_LEN 8192)
  endif()
  set(target neurodmc_fuzz_${name})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE NEURODMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  set_property(GLOBAL APPEND PROPERTY NEURODMC_UNIT_TEST_TARGETS ${target})
  add_test(NAME Fuzz.${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer $<TARGET_FILE:${target}>
            ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${ARG_RUNS} ${ARG_MAX_LEN})
  # COST: ctest starts the costliest tests first; the fuzzers are the longest (1 to 3
  # minutes each), and started last they left one core idle at the end of CI's run.
  math(EXPR cost "${ARG_RUNS} / 1000")
  set_tests_properties(Fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 900 COST ${cost})
endfunction()

# The runs add up to 720,000 inputs, spent where an input is cheap (inputs a second under
# ASan in a CI run, two fuzzers at a time on 2 cores: step-response CSVs ~3,100,
# wire records into the controller ~1,050, pattern CSVs ~2,600, controls into the plant ~430,
# scenarios ~330, plant files ~1,150, checkpoints ~1,100, sample logs ~830): about 8
# minutes of fuzzing. At 1,000,000 (200,000 wire records, 520,000 CSVs) CI took 28-29 minutes of
# its 30.
neurodmc_add_fuzzer(controller_inputs RUNS 120000 MAX_LEN 4096
  SOURCES fuzz_controller_inputs.cc
  LIBS neurodmc_controller_dds neurodmc_modeling)
neurodmc_add_fuzzer(plant_control RUNS 30000 MAX_LEN 1024
  SOURCES fuzz_plant_control.cc
  LIBS neurodmc_plant_dds neurodmc_plant_config)
neurodmc_add_fuzzer(scenario_file RUNS 10000 MAX_LEN 2048
  SOURCES fuzz_scenario_file.cc
  LIBS neurodmc_config)
neurodmc_add_fuzzer(plant_file RUNS 30000 MAX_LEN 1024
  SOURCES fuzz_plant_file.cc
  LIBS neurodmc_plant_config)
neurodmc_add_fuzzer(checkpoint_file RUNS 40000 MAX_LEN 12288
  SOURCES fuzz_checkpoint_file.cc
  LIBS neurodmc_controller_app neurodmc_modeling)
neurodmc_add_fuzzer(step_response_csv RUNS 320000 MAX_LEN 2048
  SOURCES fuzz_step_response_csv.cc
  LIBS neurodmc_controller)
neurodmc_add_fuzzer(pattern_csv RUNS 150000 MAX_LEN 1024
  SOURCES fuzz_pattern_csv.cc
  LIBS neurodmc_plant)
neurodmc_add_fuzzer(sample_log RUNS 20000 MAX_LEN 16384
  SOURCES fuzz_sample_log.cc
  LIBS neurodmc_monitor)

# The seed corpus's writer (write_seed_corpus.cc): an ordinary program, run by hand.
add_executable(neurodmc_fuzz_write_seed_corpus write_seed_corpus.cc)
target_link_libraries(neurodmc_fuzz_write_seed_corpus PRIVATE neurodmc_controller_app
                      neurodmc_modeling neurodmc_monitor GTest::gtest SQLite::SQLite3)
target_include_directories(neurodmc_fuzz_write_seed_corpus PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(neurodmc_fuzz_write_seed_corpus PRIVATE
                           NEURODMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(neurodmc_fuzz_write_seed_corpus PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

neurodmc_add_test(neurodmc_fuzz_corpus_test SOURCES corpus_test.cc LIBS neurodmc_idl)
