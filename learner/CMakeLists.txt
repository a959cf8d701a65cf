# The multilayer network, disturbance error learning, the BPP, weight files, fault
# injection. Depends on nothing of ours but neurodmc_common.
add_library(neurodmc_learner
  mlp.cc
  filtered_jacobian.cc
  bpp.cc
  disturbance_error_learner.cc
  weight_file.cc
  fault_injection.cc
  feedforward_scales.cc
  model_timing.cc
  learning_supervisor.cc
  learning_watch.cc
  window_rms.cc
)
neurodmc_expose_headers(neurodmc_learner FOLDER learner)
target_link_libraries(neurodmc_learner PUBLIC Eigen3::Eigen neurodmc_common)
