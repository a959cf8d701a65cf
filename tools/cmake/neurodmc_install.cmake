# The core libraries for other projects: `cmake --install <build> --component neurodmc_core`
# installs neurodmc_common, neurodmc_learner, neurodmc_plant and neurodmc_controller (static),
# their headers under include/neurodmc/, and a package, so that
#   find_package(neurodmc) ... target_link_libraries(app PRIVATE neurodmc::controller)
# works as the wire contract's find_package(neurodmcIdl) does (idl/CMakeLists.txt).
include(CMakePackageConfigHelpers)
set(neurodmc_core_targets neurodmc_common neurodmc_learner neurodmc_plant neurodmc_controller)
set(neurodmc_cmake_install_dir ${CMAKE_INSTALL_LIBDIR}/cmake/neurodmc)

foreach(target IN LISTS neurodmc_core_targets)
  # The exported names drop the prefix: neurodmc::controller, neurodmc::plant, ...
  string(REPLACE "neurodmc_" "" short ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${short})
  get_target_property(folder ${target} NEURODMC_HEADER_FOLDER)
  get_target_property(prefix ${target} NEURODMC_HEADER_PREFIX)
  get_target_property(headers ${target} NEURODMC_HEADERS)
  list(TRANSFORM headers PREPEND ${PROJECT_SOURCE_DIR}/${folder}/)
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/neurodmc/${prefix}
          COMPONENT neurodmc_core)
endforeach()
install(TARGETS ${neurodmc_core_targets} EXPORT neurodmcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT neurodmc_core)
install(EXPORT neurodmcTargets NAMESPACE neurodmc:: DESTINATION ${neurodmc_cmake_install_dir}
        COMPONENT neurodmc_core)

file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/neurodmcConfig.cmake @ONLY CONTENT [[
# neurodmc @PROJECT_VERSION@: the core libraries (neurodmc::common, ::learner, ::plant,
# ::controller). Headers are included as "controller/dmc.h", "plant/plant.h", ...
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.4 NO_MODULE)
# The plant library is static and uses CVODE inside: its users link SUNDIALS too.
find_dependency(SUNDIALS 6.4 COMPONENTS cvode nvecserial sunnonlinsolfixedpoint)
include("${CMAKE_CURRENT_LIST_DIR}/neurodmcTargets.cmake")
]])
write_basic_package_version_file(${CMAKE_BINARY_DIR}/neurodmcConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/neurodmcConfig.cmake ${CMAKE_BINARY_DIR}/neurodmcConfigVersion.cmake
        DESTINATION ${neurodmc_cmake_install_dir} COMPONENT neurodmc_core)
