add_library(neurodmc_random INTERFACE)
target_include_directories(neurodmc_random INTERFACE ${PROJECT_SOURCE_DIR})

add_library(neurodmc_plant
  transfer_function_matrix.cc
  transfer_function_plant.cc
  williams_otto.cc
  williams_otto_plant.cc
  signal_pattern.cc
)
target_include_directories(neurodmc_plant PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(neurodmc_plant
  PUBLIC Eigen3::Eigen neurodmc_random
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
add_subdirectory(app)
add_subdirectory(cyclone)
