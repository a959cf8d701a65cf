# The Python module `neurodmc` (pybind11, Debian's pybind11-dev): the core and the in-process
# experiments with numpy arrays in and out. It lands in build/python/, the folder to put on
# PYTHONPATH. Not in the sanitizer trees: a Python interpreter does not load an ASan/TSan
# module without the runtime preloaded.
unset(NEURODMC_PYTHON_EXECUTABLE CACHE)  # set below once the interpreter is known to fit
if(NEURODMC_SANITIZE OR NEURODMC_THREAD_SANITIZE)
  return()
endif()

# The tests need numpy and pytest (Debian's python3-numpy, python3-pytest): those live in the
# system's python3, and another python3 first on PATH (pyenv, a venv) may lack them. Unless
# the interpreter is given (-DPython3_EXECUTABLE=), take the system's when the first lacks them.
function(neurodmc_python_has_test_modules interpreter result)
  execute_process(COMMAND ${interpreter} -c "import numpy, pytest"
                  RESULT_VARIABLE missing OUTPUT_QUIET ERROR_QUIET)
  if(missing)
    set(${result} FALSE PARENT_SCOPE)
  else()
    set(${result} TRUE PARENT_SCOPE)
  endif()
endfunction()
if(NOT Python3_EXECUTABLE)
  find_program(NEURODMC_PATH_PYTHON python3)
  if(NEURODMC_PATH_PYTHON)
    neurodmc_python_has_test_modules(${NEURODMC_PATH_PYTHON} path_python_fits)
    if(NOT path_python_fits)
      # CMake's system prefixes only (/usr/bin on Debian), not PATH.
      find_program(NEURODMC_SYSTEM_PYTHON python3 NO_CMAKE_ENVIRONMENT_PATH
                   NO_SYSTEM_ENVIRONMENT_PATH)
      if(NEURODMC_SYSTEM_PYTHON)
        neurodmc_python_has_test_modules(${NEURODMC_SYSTEM_PYTHON} system_python_fits)
        if(system_python_fits)
          set(Python3_EXECUTABLE ${NEURODMC_SYSTEM_PYTHON} CACHE FILEPATH
              "the Python the module is built for")
        endif()
      endif()
    endif()
  endif()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "neurodmc: no Python module (install pybind11-dev and python3-dev)")
  return()
endif()

# The module's own header (bindings.h), exposed like every library's; the module itself is a
# shared object that no target links, so this small interface carries its include root.
add_library(neurodmc_python_bindings INTERFACE)
neurodmc_expose_headers(neurodmc_python_bindings FOLDER tools/python)
target_link_libraries(neurodmc_python_bindings INTERFACE pybind11::headers Python3::Module)

# NO_EXTRAS: no LTO (the static libraries are not LTO objects; it only lengthened the link).
pybind11_add_module(neurodmc_python MODULE NO_EXTRAS module.cc plant.cc step_response_model.cc
                    dmc.cc mlp.cc learner.cc run_scenario.cc)
target_link_libraries(neurodmc_python PRIVATE neurodmc_python_bindings neurodmc_experiment)
set_target_properties(neurodmc_python PROPERTIES OUTPUT_NAME neurodmc UNITY_BUILD OFF
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
set(NEURODMC_PYTHON_MODULE_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL
    "the folder that holds the neurodmc Python module")

neurodmc_python_has_test_modules(${Python3_EXECUTABLE} python_fits)
if(NOT python_fits)
  message(WARNING "neurodmc: ${Python3_EXECUTABLE} has no numpy or pytest: the Python tests "
                  "are not registered (install python3-numpy and python3-pytest, or pass "
                  "-DPython3_EXECUTABLE=)")
  return()
endif()
set(NEURODMC_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL
    "the interpreter the module is built for (tests/python runs pytest with it)")
