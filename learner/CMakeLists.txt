add_library(neurodmc_learner
  mlp.cc
  bpp.cc
  disturbance_error_learner.cc
  weight_file.cc
  fault_injection.cc
)
target_include_directories(neurodmc_learner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(neurodmc_learner PUBLIC Eigen3::Eigen neurodmc_random)
