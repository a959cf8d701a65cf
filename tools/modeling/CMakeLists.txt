# Where a plant meets the controller's model: step responses sampled from a plant model or
# measured on a simulator. The one library that links both the plant and the controller.
add_library(neurodmc_modeling plant_step_response.cc)
neurodmc_expose_headers(neurodmc_modeling FOLDER tools/modeling)
target_link_libraries(neurodmc_modeling PUBLIC neurodmc_controller neurodmc_plant)
