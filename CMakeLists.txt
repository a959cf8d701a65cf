cmake_minimum_required(VERSION 3.22)
project(neurodmc VERSION 0.1.0 LANGUAGES CXX)

# One project; the core libraries (plant/, controller/, learner/) are pure C++ on Eigen
# (and SUNDIALS for the plant), and the tools and process shells sit on top of them.
option(NEURODMC_BUILD_TESTS "Build the unit and integration tests" ON)
option(NEURODMC_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(NEURODMC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# tools/test --sanitize turns this off: the unit tests then run once, in the sanitizer tree,
# and the Release tree builds and runs the multi-process and house tests only.
option(NEURODMC_RELEASE_UNIT_TESTS "Build and run the unit tests in this (non-sanitizer) tree" ON)
# Each target's sources compiled as a few combined files: the heavy headers (Fast DDS, Eigen,
# CLI11, gtest) are parsed once per batch, not once per file. With -O2 (below) a clean
# Release build on two cores went from 11 to 7 minutes. A batch can hide a file's missing
# include when an earlier file of the batch has it: -DNEURODMC_UNITY_BUILD=OFF compiles
# file by file and shows it.
option(NEURODMC_UNITY_BUILD "Compile each target's sources in batches" ON)
set(CMAKE_UNITY_BUILD ${NEURODMC_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)

# Position-independent code everywhere: the Python module (tools/python) is a shared object
# that links the static core and tool libraries. On x86-64 -fPIC costs the executables
# nothing measurable (Debian's GCC already builds them as PIE).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 rather than CMake's -O3: the same results to the bit (no fast-math, no FMA on the
# baseline x86-64; summary.json of neurodmc-experiment all is byte-identical), the per-sample
# path no slower in neurodmc-bench-core, and the heaviest files compile in about two thirds
# of the time.
string(REPLACE "-O3" "-O2" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")

# Every executable lands in build/bin/ and is named neurodmc-*.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_compile_options(-Wall -Wextra -Wshadow -Werror)
if(NEURODMC_SANITIZE)
  # -O1 -g1, as the ASan manual advises: Eigen at -O0 made two identification tests take
  # 90 and 72 s, and line tables are all a sanitizer's stack trace needs. GCC 12's
  # maybe-uninitialized warns falsely inside libstdc++'s <regex> at -O1 with ASan.
  add_compile_options(-O1 -g1 $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>
                      -fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# ThreadSanitizer (tools/test --threads, build/tsan): the unit tests and the lockstep
# multi-process tests, whose processes run listener, clock, checkpoint and recorder threads.
option(NEURODMC_THREAD_SANITIZE "Build with ThreadSanitizer" OFF)
if(NEURODMC_THREAD_SANITIZE)
  if(NEURODMC_SANITIZE)
    message(FATAL_ERROR "NEURODMC_THREAD_SANITIZE and NEURODMC_SANITIZE exclude each other")
  endif()
  add_compile_options(-O1 -g1 -fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
# libFuzzer targets (tests/fuzz) in the sanitizer tree: every file is compiled with the
# fuzzer's coverage instrumentation, so that the fuzzers see which branches of the parsers
# and adapters an input reached (the unit tests linked from the same objects do not call it).
option(NEURODMC_FUZZ "Build the libFuzzer targets (Clang, with NEURODMC_SANITIZE)" OFF)
if(NEURODMC_FUZZ)
  if(NOT NEURODMC_SANITIZE OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "NEURODMC_FUZZ needs Clang and NEURODMC_SANITIZE=ON "
                        "(CC=clang CXX=clang++ cmake ... -DNEURODMC_SANITIZE=ON -DNEURODMC_FUZZ=ON)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS arkode nvecserial)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)

include(GNUInstallDirs)
include(tools/cmake/neurodmc_headers.cmake)

add_subdirectory(learner)
add_subdirectory(idl)
add_subdirectory(plant)
add_subdirectory(controller)
add_subdirectory(tools)
neurodmc_add_header_check()
include(tools/cmake/neurodmc_install.cmake)

if(NEURODMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
