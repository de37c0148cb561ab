cmake_minimum_required(VERSION 3.22)
project(tethys VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(TETHYS_BUILD_TESTS "Build the tests" ON)
option(TETHYS_BUILD_BENCH "Build the benchmarks" OFF)
option(TETHYS_BUILD_APP "Build the tethys command-line program" ON)
option(TETHYS_BUILD_FUZZ "Build the libFuzzer target (clang, make fuzz)" OFF)
# The Python package (python/, pybind11): not with sanitizers (the interpreter is not built with
# them).
if(TETHYS_SANITIZE)
  set(_tethys_python_default OFF)
else()
  set(_tethys_python_default ON)
endif()
option(TETHYS_BUILD_PYTHON "Build the Python package (import tethys)" ${_tethys_python_default})
set(TETHYS_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

if(TETHYS_SANITIZE)
  add_compile_options(-fsanitize=${TETHYS_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${TETHYS_SANITIZE})
endif()

find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(SUNDIALS 6 CONFIG REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)

# The library's sources by layer, from the bottom up (docs/architecture.md).
set(TETHYS_LIBRARY_SOURCES
  src/profile/profile.cpp
  src/compile/validate.cpp
  src/compile/compile.cpp
  src/compile/separations.cpp
  src/compile/modal_integrals.cpp
  src/compile/state_names.cpp
  src/mechanics/orbit.cpp
  src/mechanics/gravity.cpp
  src/mechanics/link_rigid.cpp
  src/mechanics/body_actuators.cpp
  src/mechanics/link_beads.cpp
  src/mechanics/link_tether.cpp
  src/mechanics/tether_strain.cpp
  src/mechanics/tether_chart.cpp
  src/environment/earth.cpp
  src/environment/atmosphere.cpp
  src/environment/bare_tether.cpp
  src/environment/environment_forces.cpp
  src/environment/igrf14.cpp
  src/environment/ionosphere.cpp
  src/environment/igrf14_history.cpp
  src/environment/magnetic.cpp
  src/environment/mean_elements.cpp
  src/environment/nrlmsise00.cpp
  src/environment/nrlmsise00_coefficients.cpp
  src/environment/space_weather.cpp
  src/chain/dynamics.cpp
  src/chain/chain_solve.cpp
  src/chain/newton_matrix.cpp
  src/chain/actuators.cpp
  src/chain/sampled_actuators.cpp
  src/chain/length_equation.cpp
  src/chain/reference_orbit.cpp
  src/chain/rate_jumps.cpp
  src/chain/stop_checks.cpp
  src/outputs/outputs.cpp
  src/outputs/output_table.cpp
  src/outputs/invariants.cpp
  src/outputs/geometry.cpp
  src/integrate/events.cpp
  src/integrate/model_changes.cpp
  src/integrate/simulate.cpp
  src/integrate/rebase_reference.cpp
  src/integrate/separation.cpp
  src/integrate/cut_within.cpp
  src/integrate/stiffness.cpp
  src/integrate/steppers.cpp
  src/analysis/initial_state.cpp
  src/analysis/holding_forces.cpp
  src/analysis/equilibrium.cpp
  src/analysis/time_scales.cpp
  src/analysis/linearization.cpp
  src/analysis/relative_motion.cpp
  src/analysis/relative_equilibrium.cpp
  src/analysis/equilibrium_recombination.cpp
  src/scenario/scenario_yaml.cpp
  src/scenario/yaml_reader.cpp
  src/scenario/scenario_events.cpp
  src/scenario/scenario_sections.cpp
  src/scenario/scenario_environment.cpp
  src/scenario/overrides.cpp
  src/scenario/regular_file.cpp
  src/version.cpp
)
list(TRANSFORM TETHYS_LIBRARY_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/)
# The library, and the command line's run bookkeeping (results files, run statistics: not part of
# the installed library), compiled once for the program, the tests and the Python module:
# position-independent (the module is a shared object) with -fno-semantic-interposition, which
# keeps the library's own calls direct and inlinable; paired runs of the profiling driver find
# its hot path as fast as the executable's own code (scripts/pic_ratio.py, docs/performance.md).
add_library(tethys ${TETHYS_LIBRARY_SOURCES})
target_include_directories(tethys PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# (the library's own headers by their path under src/: "chain/workspace.hpp")
target_include_directories(tethys PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tethys PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
          SUNDIALS::sunmatrixdense_shared yaml-cpp nlohmann_json::nlohmann_json)
# (on its one unit: a definition for the whole library would have to match the precompiled
# header's in every target that reuses it)
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/version.cpp PROPERTIES
  COMPILE_DEFINITIONS TETHYS_VERSION="${PROJECT_VERSION}")
add_library(tethys_run_io STATIC src/run/results_writer.cpp src/run/run_summary.cpp
            src/run/run_recorder.cpp src/run/run_state.cpp src/run/equilibria_json.cpp
            src/run/geometry_file.cpp src/run/action_json.cpp
            src/run/output_files.cpp)
target_include_directories(tethys_run_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tethys_run_io PUBLIC tethys PRIVATE nlohmann_json::nlohmann_json)
foreach(t tethys tethys_run_io)
  set_target_properties(${t} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${t} PRIVATE -Wall -Wextra -Wno-unused-parameter
                                      -fno-semantic-interposition)
endforeach()
add_library(tethys::tethys ALIAS tethys)
# Precompiled headers: what nearly every unit of the library parses (Eigen's dense modules, the
# standard library), parsed once per build instead of once per unit (docs/performance.md 6).
set(TETHYS_PRECOMPILED_HEADERS <algorithm> <cmath> <functional> <memory> <stdexcept> <string>
    <vector> <Eigen/Dense>)
target_precompile_headers(tethys PRIVATE ${TETHYS_PRECOMPILED_HEADERS})
target_precompile_headers(tethys_run_io REUSE_FROM tethys)

if(TETHYS_BUILD_APP)
  find_package(CLI11 CONFIG REQUIRED)
  # The viewer page of `tethys view` (viewer/): three.js from npm (viewer/package-lock.json,
  # installed by scripts/install_deps.sh) bundled by esbuild into one script, embedded in the
  # program with the page template (viewer/embed.mjs). Nothing is fetched at build or view time.
  find_program(TETHYS_NODE node REQUIRED)
  set(_viewer ${PROJECT_SOURCE_DIR}/viewer)
  set(_esbuild ${_viewer}/node_modules/.bin/esbuild)
  if(NOT EXISTS ${_esbuild} OR NOT EXISTS ${_viewer}/node_modules/three/package.json)
    message(FATAL_ERROR "viewer/node_modules is missing: run scripts/install_deps.sh "
                        "(npm ci in viewer/, from its package-lock.json)")
  endif()
  file(GLOB _viewer_sources CONFIGURE_DEPENDS ${_viewer}/src/*)
  set(_bundle ${CMAKE_BINARY_DIR}/viewer/viewer.js)
  set(_assets ${CMAKE_BINARY_DIR}/viewer/viewer_assets.cpp)
  add_custom_command(OUTPUT ${_bundle}
    COMMAND ${_esbuild} ${_viewer}/src/main.js --bundle --format=iife --minify
            --target=es2020 --log-level=warning --outfile=${_bundle}
    DEPENDS ${_viewer_sources} ${_viewer}/package-lock.json
    WORKING_DIRECTORY ${_viewer} COMMENT "Bundling the viewer (three.js, esbuild)")
  add_custom_command(OUTPUT ${_assets}
    COMMAND ${TETHYS_NODE} ${_viewer}/embed.mjs ${_viewer}/src/page.html ${_bundle} ${_assets}
    DEPENDS ${_bundle} ${_viewer}/src/page.html ${_viewer}/embed.mjs
    COMMENT "Embedding the viewer page")
  add_executable(tethys_app apps/tethys/main.cpp apps/tethys/run_command.cpp
    apps/tethys/check_command.cpp apps/tethys/plot_command.cpp apps/tethys/prepare.cpp
    apps/tethys/modes_command.cpp
    apps/tethys/equilibria_command.cpp
    apps/tethys/modes_sweep.cpp
    apps/tethys/view_command.cpp ${_assets})
  set_target_properties(tethys_app PROPERTIES OUTPUT_NAME tethys)
  target_link_libraries(tethys_app PRIVATE tethys::tethys tethys_run_io CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(tethys_app PRIVATE TETHYS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()

if(TETHYS_BUILD_TESTS)
  enable_testing()
endif()

# (before the tests: install_consumer reads where the package installs)
if(TETHYS_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(TETHYS_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# What `make run` needs, without the tests: the program (with the viewer) and the Python package.
add_custom_target(programs)
if(TETHYS_BUILD_APP)
  add_dependencies(programs tethys_app)
endif()
if(TETHYS_BUILD_PYTHON)
  add_dependencies(programs tethys_python)
endif()

if(TETHYS_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(TETHYS_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

include(GNUInstallDirs)
install(TARGETS tethys EXPORT tethysTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/tethys DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT tethysTargets NAMESPACE tethys:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tethys)
# find_package(tethys CONFIG) for programs that embed the library (examples/embed).
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/tethysConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tethysConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tethys)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tethysConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tethysConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/tethysConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tethys)
