add_library(neurodmc_controller
  step_response_model.cc
  dmc.cc
  neural_dmc.cc
  rejection.cc
  controller_node.cc
  clocked_inputs.cc
  step_test_plan.cc
  step_response_identification.cc
)
target_include_directories(neurodmc_controller PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(neurodmc_controller PUBLIC Eigen3::Eigen neurodmc_learner neurodmc_plant)
add_subdirectory(app)
