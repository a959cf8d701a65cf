# The plant models behind one interface, and the disturbance and set-point patterns.
# Depends on nothing of ours but neurodmc_common (and SUNDIALS, privately).
add_library(neurodmc_plant
  transfer_function_matrix.cc
  transfer_function_plant.cc
  williams_otto.cc
  williams_otto_plant.cc
  signal_pattern.cc
)
neurodmc_expose_headers(neurodmc_plant FOLDER plant)
target_link_libraries(neurodmc_plant
  PUBLIC Eigen3::Eigen neurodmc_common
  PRIVATE SUNDIALS::arkode SUNDIALS::nvecserial)
add_subdirectory(app)
add_subdirectory(cyclone)
