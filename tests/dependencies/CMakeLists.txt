# The house's arrows, proven by the build itself. The tests are labelled house: they check
# the build of the Release tree, so the sanitizer pass (which builds only the unit tests)
# leaves them out.
#
# Include probes: each is a one-line source that includes one header and links one library,
# so it sees only that library's include roots (tools/cmake/neurodmc_headers.cmake). A
# forbidden edge must fail to compile, with the compiler naming the missing header; the
# allowed controls must compile, so a failure means the edge, not a broken probe. The probes
# are EXCLUDE_FROM_ALL: only these tests build them.
set(probe_dir ${CMAKE_CURRENT_BINARY_DIR}/include_probes)
function(neurodmc_include_probe name library header expectation)
  set(source ${probe_dir}/${name}.cc)
  set(text "#include \"${header}\"\nint neurodmc_include_probe_${name}() { return 0; }\n")
  if(EXISTS ${source})
    file(READ ${source} old)
  endif()
  if(NOT old STREQUAL text)  # rewrite only on change: no rebuild at every configure
    file(WRITE ${source} "${text}")
  endif()
  add_library(include_probe_${name} OBJECT EXCLUDE_FROM_ALL ${source})
  set_target_properties(include_probe_${name} PROPERTIES UNITY_BUILD OFF)
  target_link_libraries(include_probe_${name} PRIVATE ${library})
  set(test IncludeRules.${name})
  add_test(NAME ${test}
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target include_probe_${name})
  # One build at a time in the build tree (ninja does not lock it).
  set_tests_properties(${test} PROPERTIES LABELS house RESOURCE_LOCK build_tree)
  if(expectation STREQUAL "forbidden")
    string(REPLACE "." "\\." pattern "${header}: No such file or directory")
    set_tests_properties(${test} PROPERTIES PASS_REGULAR_EXPRESSION "${pattern}")
  elseif(NOT expectation STREQUAL "allowed")
    message(FATAL_ERROR "include probe ${name}: expectation is allowed or forbidden")
  endif()
endfunction()

# The core: learner and plant depend on nothing of ours but common; the controller may use
# the learner, and knows neither the plant nor the transport.
neurodmc_include_probe(learner_uses_common neurodmc_learner common/random.h allowed)
neurodmc_include_probe(learner_to_plant neurodmc_learner plant/plant.h forbidden)
neurodmc_include_probe(learner_to_controller neurodmc_learner controller/dmc.h forbidden)
neurodmc_include_probe(plant_uses_common neurodmc_plant common/random.h allowed)
neurodmc_include_probe(plant_to_controller neurodmc_plant controller/dmc.h forbidden)
neurodmc_include_probe(plant_to_learner neurodmc_plant learner/mlp.h forbidden)
neurodmc_include_probe(controller_uses_learner neurodmc_controller learner/mlp.h allowed)
neurodmc_include_probe(controller_to_plant neurodmc_controller plant/plant.h forbidden)
neurodmc_include_probe(controller_to_idl neurodmc_controller idl/types.h forbidden)
neurodmc_include_probe(controller_to_tools neurodmc_controller tools/config/scenario.h forbidden)
neurodmc_include_probe(common_to_plant neurodmc_common plant/plant.h forbidden)
# The shells: the plant process reads only the plant's part of a scenario, so it links
# neither the controller nor the learner; the process support knows no configuration.
neurodmc_include_probe(plant_app_uses_plant_scenario neurodmc_plant_app
                       tools/config/plant_scenario.h allowed)
neurodmc_include_probe(plant_app_to_scenario neurodmc_plant_app tools/config/scenario.h forbidden)
neurodmc_include_probe(plant_app_to_controller neurodmc_plant_app controller/dmc.h forbidden)
neurodmc_include_probe(plant_app_to_learner neurodmc_plant_app learner/mlp.h forbidden)
neurodmc_include_probe(process_uses_common neurodmc_process common/config_error.h allowed)
neurodmc_include_probe(process_to_config neurodmc_process tools/config/config_node.h forbidden)
neurodmc_include_probe(metrics_to_controller neurodmc_metrics controller/dmc.h forbidden)
neurodmc_include_probe(plant_config_to_controller neurodmc_plant_config controller/dmc.h forbidden)
neurodmc_include_probe(config_uses_controller neurodmc_config controller/dmc.h allowed)
# The keystore knows no DDS: processes of either vendor check their enclave with it.
neurodmc_include_probe(keystore_uses_keystore neurodmc_keystore tools/keystore/enclave_check.h
                       allowed)
neurodmc_include_probe(keystore_to_idl neurodmc_keystore idl/participant.h forbidden)

# What the binaries link: the plant processes carry no controller or learner code. The
# controller binary is the control: it must have them, or the check proves nothing.
set(no_core ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake)
foreach(binary neurodmc-plant neurodmc-cyclone-plant)
  if(TARGET ${binary})
    add_test(NAME LinkRules.${binary}_has_no_controller_or_learner
             COMMAND ${CMAKE_COMMAND} -DBINARY=$<TARGET_FILE:${binary}>
                     "-DPATTERN=neurodmc::(controller|learner)::" -DEXPECT=absent -P ${no_core})
    set_tests_properties(LinkRules.${binary}_has_no_controller_or_learner PROPERTIES LABELS house)
  endif()
endforeach()
add_test(NAME LinkRules.neurodmc-controller_has_the_controller
         COMMAND ${CMAKE_COMMAND} -DBINARY=$<TARGET_FILE:neurodmc-controller>
                 "-DPATTERN=neurodmc::(controller|learner)::" -DEXPECT=present -P ${no_core})
set_tests_properties(LinkRules.neurodmc-controller_has_the_controller PROPERTIES LABELS house)

# The installed core: `cmake --install` into the build tree, then a project of its own finds
# it with find_package(neurodmc) and runs a DMC step on a plant model.
set(consumer_prefix ${CMAKE_BINARY_DIR}/tests/dependencies/install)
set(consumer_build ${CMAKE_BINARY_DIR}/tests/dependencies/core_consumer)
add_test(NAME InstalledCore.FindPackageBuildsAndRuns
  COMMAND ${CMAKE_COMMAND}
          -DNEURODMC_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DNEURODMC_BINARY_DIR=${CMAKE_BINARY_DIR}
          -DPREFIX=${consumer_prefix} -DCONSUMER_BUILD_DIR=${consumer_build}
          -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          -DCXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/build_core_consumer.cmake)
set_tests_properties(InstalledCore.FindPackageBuildsAndRuns PROPERTIES
  LABELS house TIMEOUT 300 PASS_REGULAR_EXPRESSION "consumer: first move [-0-9.e]+ finite")
