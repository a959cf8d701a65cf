# Include roots that enforce the house's arrows.
#
# Every header is included by its path from the source root ("plant/plant.h",
# "tools/config/scenario.h"), but no target sees the source root. Each library instead exposes
# a root of its own in the build tree, holding links to its own headers only:
#
#   build/include_roots/neurodmc_plant/plant/plant.h -> <source>/plant/plant.h
#
# A target sees the roots of the libraries it links, and nothing else. So an include across
# an edge the link graph does not have ("controller/dmc.h" from learner/, "tools/config/..."
# from tools/process/) fails to compile, and tests/dependencies/ proves it.

# neurodmc_expose_headers(<target> FOLDER <folder> [AS <prefix>] [HEADERS <h>...])
#   FOLDER:  the headers' folder, relative to the source root.
#   AS:      the path they are included by (default: FOLDER), e.g. tools/common AS common.
#   HEADERS: the file names to expose (default: every *.h directly in FOLDER). Two libraries
#            that share a folder each name their own.
function(neurodmc_expose_headers target)
  cmake_parse_arguments(ARG "" "FOLDER;AS" "HEADERS" ${ARGN})
  if(NOT ARG_FOLDER)
    message(FATAL_ERROR "neurodmc_expose_headers(${target}): FOLDER is required")
  endif()
  if(NOT ARG_AS)
    set(ARG_AS ${ARG_FOLDER})
  endif()
  set(source_folder ${PROJECT_SOURCE_DIR}/${ARG_FOLDER})
  if(NOT ARG_HEADERS)
    # CONFIGURE_DEPENDS: a header added later re-runs the configuration, and gets its link.
    file(GLOB found CONFIGURE_DEPENDS RELATIVE ${source_folder} ${source_folder}/*.h)
    set(ARG_HEADERS ${found})
  endif()
  set(root ${CMAKE_BINARY_DIR}/include_roots/${target})
  set(staged ${root}/${ARG_AS})
  file(REMOVE_RECURSE ${staged})
  file(MAKE_DIRECTORY ${staged})
  foreach(header IN LISTS ARG_HEADERS)
    if(NOT EXISTS ${source_folder}/${header})
      message(FATAL_ERROR "neurodmc_expose_headers(${target}): no ${ARG_FOLDER}/${header}")
    endif()
    file(CREATE_LINK ${source_folder}/${header} ${staged}/${header} SYMBOLIC)
  endforeach()
  get_target_property(type ${target} TYPE)
  set(scope PUBLIC)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set(scope INTERFACE)
  endif()
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${root}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/neurodmc>)
  set_property(TARGET ${target} PROPERTY NEURODMC_HEADER_FOLDER ${ARG_FOLDER})
  set_property(TARGET ${target} PROPERTY NEURODMC_HEADER_PREFIX ${ARG_AS})
  set_property(TARGET ${target} PROPERTY NEURODMC_HEADERS ${ARG_HEADERS})
  set_property(GLOBAL APPEND PROPERTY NEURODMC_HEADER_TARGETS ${target})
endfunction()

# neurodmc_add_header_check(): the target neurodmc_header_check (not built by default;
# tools/check_style builds it). It compiles every exposed header alone, with only the include
# roots of its own library, so that a header that leans on an include it does not make
# (one the unity build's batch or an earlier include happened to provide) fails there.
function(neurodmc_add_header_check)
  get_property(targets GLOBAL PROPERTY NEURODMC_HEADER_TARGETS)
  add_custom_target(neurodmc_header_check)
  foreach(target IN LISTS targets)
    get_target_property(headers ${target} NEURODMC_HEADERS)
    get_target_property(prefix ${target} NEURODMC_HEADER_PREFIX)
    set(sources)
    foreach(header IN LISTS headers)
      string(MAKE_C_IDENTIFIER ${header} name)
      set(source ${CMAKE_BINARY_DIR}/header_check/${target}/${name}.cc)
      file(CONFIGURE OUTPUT ${source} CONTENT "#include \"${prefix}/${header}\"\n")
      list(APPEND sources ${source})
    endforeach()
    add_library(${target}_header_check OBJECT EXCLUDE_FROM_ALL ${sources})
    set_target_properties(${target}_header_check PROPERTIES UNITY_BUILD OFF)
    # Parsing is the check: no code, no object file (ninja does not ask for one).
    target_compile_options(${target}_header_check PRIVATE -fsyntax-only)
    target_link_libraries(${target}_header_check PRIVATE ${target})
    add_dependencies(neurodmc_header_check ${target}_header_check)
  endforeach()
endfunction()
