# The Python package: tethys/_core (pybind11) and the pure-Python modules, assembled in
# build/python/tethys so that `PYTHONPATH=build/python /usr/bin/python3 -c "import tethys"` works
# from the build tree; `cmake --install` puts the package in the interpreter's site directory.
if(EXISTS /usr/bin/python3 AND NOT DEFINED Python_EXECUTABLE)
  # Debian's interpreter (numpy, pandas, dask from apt), not whichever python3 is first on PATH.
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(TETHYS_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/tethys)
pybind11_add_module(tethys_core MODULE src/module.cpp src/simulate_binding.cpp)
set_target_properties(tethys_core PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${TETHYS_PYTHON_DIR})
target_link_libraries(tethys_core PRIVATE tethys tethys_run_io nlohmann_json::nlohmann_json)
target_compile_options(tethys_core PRIVATE -Wall -Wextra -Wno-unused-parameter)

# The pure-Python modules, and the run figures' script with its file writing (one source each:
# scripts/plot_run.py and scripts/output_files.py, copied in as _plot_run and _output_files).
set(_py_sources __init__.py sweep.py _sweep_cluster.py _sweep_files.py geometry.py)
set(_py_outputs)
foreach(f ${_py_sources})
  add_custom_command(OUTPUT ${TETHYS_PYTHON_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/tethys/${f} ${TETHYS_PYTHON_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tethys/${f})
  list(APPEND _py_outputs ${TETHYS_PYTHON_DIR}/${f})
endforeach()
foreach(f plot_run output_files)
  add_custom_command(OUTPUT ${TETHYS_PYTHON_DIR}/_${f}.py
    COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/scripts/${f}.py ${TETHYS_PYTHON_DIR}/_${f}.py
    DEPENDS ${PROJECT_SOURCE_DIR}/scripts/${f}.py)
  list(APPEND _py_outputs ${TETHYS_PYTHON_DIR}/_${f}.py)
endforeach()
add_custom_target(tethys_python ALL DEPENDS ${_py_outputs} tethys_core)

# Where `cmake --install` puts the package, relative to the prefix: the interpreter's
# site-packages (Debian's scheme says local/lib/python3.X/dist-packages for /usr/local: the
# prefix is already /usr/local, so lib/python3.X/dist-packages).
execute_process(COMMAND ${Python_EXECUTABLE} -c
  "import sysconfig; p = sysconfig.get_path('purelib', vars={'base': ''}).lstrip('/'); print(p[len('local/'):] if p.startswith('local/') else p)"
  OUTPUT_VARIABLE _site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(TETHYS_PYTHON_INSTALL_DIR ${_site} CACHE STRING
    "Where the Python package is installed, relative to CMAKE_INSTALL_PREFIX")
install(DIRECTORY ${TETHYS_PYTHON_DIR} DESTINATION ${TETHYS_PYTHON_INSTALL_DIR})
set(TETHYS_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "the interpreter of the package")

if(TETHYS_BUILD_TESTS)
  add_test(NAME python_package
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_package PROPERTIES LABELS "python"
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;TETHYS_BUILD_DIR=${CMAKE_BINARY_DIR};TETHYS_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    TIMEOUT 900)
endif()
