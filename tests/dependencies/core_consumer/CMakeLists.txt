# A project of its own that uses the installed neurodmc core (the InstalledCore test).
cmake_minimum_required(VERSION 3.22)
project(neurodmc_core_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(neurodmc 0.1 REQUIRED)
add_executable(neurodmc-core-consumer main.cc)
target_link_libraries(neurodmc-core-consumer PRIVATE neurodmc::controller neurodmc::plant)
