find_package(GTest CONFIG REQUIRED)

add_library(tethys_test_support STATIC support/dense_reference.cpp support/random_chain.cpp
  support/paper_systems.cpp
  support/run_series.cpp support/scenario_text.cpp support/invariant_record.cpp)
# White-box tests read the pipeline's private caches (src/chain/workspace.hpp).
target_include_directories(tethys_test_support PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tethys_test_support PUBLIC tethys::tethys tethys_run_io GTest::gtest)

set(TETHYS_UNIT_TESTS
  geometry_test
  modes_test
  equilibrium_test
  chain_solve_test
  environment_test
  electrodynamics_test
  reference_orbit_test
  gravity_test
  reel_control_test
  reel_tension_test
  offset_control_test
  mass_matrix_test
  conservation_test
  frequencies_test
  deployment_test
  scenario_test
  regression_test
  attitude_test
  loads_test
  integrator_test
  cross_check_test
  small_cholesky_test
  memory_safety_test
  tether_forces_test
  input_refusal_test
  run_statistics_test
  modal_integrals_test
  fuzz_replay_test
  profile_orbit_test
  newton_matrix_test
  implicit_damping_test
  pinned_orbit_test
  scenario_headers_test
  section_shape_test
)
foreach(t ${TETHYS_UNIT_TESTS})
  add_executable(${t} unit/${t}.cpp)
  if(t STREQUAL "fuzz_replay_test")
    target_sources(${t} PRIVATE ${PROJECT_SOURCE_DIR}/fuzz/fuzz_input.cpp)
  endif()
  target_link_libraries(${t} PRIVATE tethys_test_support GTest::gtest_main SUNDIALS::arkode_shared
                                     SUNDIALS::nvecserial_shared)
  add_test(NAME ${t} COMMAND ${t})
  set_tests_properties(${t} PROPERTIES LABELS unit)
  target_compile_definitions(${t} PRIVATE TETHYS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# The 1e-9 energy balance of the controlled reels integrates 15,000 s with 0.02 s outputs: 11 s in
# a Release build, over 4 minutes under the sanitizers. It runs in the Release pass of make test
# (label physics), not in the sanitizer pass (label unit), which runs the other reel tests.
set_tests_properties(reel_tension_test PROPERTIES ENVIRONMENT
                     "GTEST_FILTER=-ReelTension.EnergyBalanceClosesToE9OfTheWork")
add_test(NAME reel_energy_balance COMMAND reel_tension_test
         --gtest_filter=ReelTension.EnergyBalanceClosesToE9OfTheWork)
set_tests_properties(reel_energy_balance PROPERTIES LABELS physics)
# Likewise the environment's long runs (4.5 s in Release, 100 s under the sanitizers): a day of a
# lone body under J2, BICEPS's energy along tethers and its balance with drag (0.5 s outputs).
set(TETHYS_ENVIRONMENT_RUNS
    "Environment.J2TurnsTheNodeAndThePerigeeAtTheSecularRates:Environment.ZonalGravityAlongTethersConservesEnergy:Environment.DragBalancesTheEnergy:Environment.J2ShiftsThePitchLibrationByTheClosedForm")
set_tests_properties(environment_test PROPERTIES ENVIRONMENT
                     "GTEST_FILTER=-${TETHYS_ENVIRONMENT_RUNS}")
add_test(NAME environment_energy COMMAND environment_test --gtest_filter=${TETHYS_ENVIRONMENT_RUNS})
set_tests_properties(environment_energy PROPERTIES LABELS physics)
set_tests_properties(reference_orbit_test PROPERTIES ENVIRONMENT
                     "GTEST_FILTER=-ReferenceOrbit.FreeFlightDriftGrowsLinearly")
add_test(NAME free_flight COMMAND reference_orbit_test
         --gtest_filter=ReferenceOrbit.FreeFlightDriftGrowsLinearly)
set_tests_properties(free_flight PROPERTIES LABELS physics)
set(TETHYS_ELECTRODYNAMICS_RUNS "Electrodynamics.LorentzForceBalancesTheEnergy")
set_tests_properties(electrodynamics_test PROPERTIES ENVIRONMENT
                     "GTEST_FILTER=-${TETHYS_ELECTRODYNAMICS_RUNS}")
add_test(NAME electrodynamics_energy
         COMMAND electrodynamics_test --gtest_filter=${TETHYS_ELECTRODYNAMICS_RUNS})
set_tests_properties(electrodynamics_energy PROPERTIES LABELS physics)

# The C++ evaluation the Python package's tests compare against (python/tests).
add_executable(derivative_dump support/derivative_dump.cpp)
target_link_libraries(derivative_dump PRIVATE tethys::tethys)

# The command-line program, run as a user would.
if(TETHYS_BUILD_APP)
  add_library(tethys_cli_support STATIC support/cli_process.cpp)
  target_include_directories(tethys_cli_support PUBLIC support)
  target_link_libraries(tethys_cli_support PUBLIC nlohmann_json::nlohmann_json)
  target_compile_definitions(tethys_cli_support PRIVATE TETHYS_EXE="$<TARGET_FILE:tethys_app>")
  foreach(t cli_test output_safety_test)
    add_executable(${t} unit/${t}.cpp)
    target_link_libraries(${t} PRIVATE tethys_cli_support GTest::gtest_main)
    target_compile_definitions(${t} PRIVATE TETHYS_EXE="$<TARGET_FILE:tethys_app>"
                                            TETHYS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(${t} tethys_app)
    add_test(NAME ${t} COMMAND ${t})
    set_tests_properties(${t} PROPERTIES LABELS cli)
  endforeach()
endif()

# The hot path allocates nothing: the test replaces the C library's allocation functions (see
# its header), which the sanitizers' runtime replaces too: not in a sanitizer build (what it
# checks does not change there; the Release pass runs it).
if(NOT TETHYS_SANITIZE)
  add_executable(no_malloc_test unit/no_malloc_test.cpp)
  target_link_libraries(no_malloc_test PRIVATE tethys_test_support GTest::gtest_main)
  add_test(NAME no_malloc_test COMMAND no_malloc_test)
  set_tests_properties(no_malloc_test PROPERTIES LABELS unit)
endif()

# The installed package (find_package(tethys CONFIG)) used by a separate project, examples/embed.
add_test(NAME install_consumer COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
  -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${PROJECT_BINARY_DIR}/install_consumer
  "-DPYTHON_SITE=$<$<BOOL:${TETHYS_BUILD_PYTHON}>:${TETHYS_PYTHON_INSTALL_DIR}>"
  -DPYTHON=${TETHYS_PYTHON_EXECUTABLE}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS install)

# Formatting is enforced: every tracked C++ file must be clang-format clean.
find_program(CLANG_FORMAT_EXE NAMES clang-format clang-format-14)
if(CLANG_FORMAT_EXE)
  file(GLOB_RECURSE TETHYS_FORMAT_FILES ${PROJECT_SOURCE_DIR}/src/*.cpp ${PROJECT_SOURCE_DIR}/src/*.hpp
       ${PROJECT_SOURCE_DIR}/include/*.hpp ${PROJECT_SOURCE_DIR}/apps/*.cpp ${PROJECT_SOURCE_DIR}/tests/*.cpp
       ${PROJECT_SOURCE_DIR}/tests/*.hpp ${PROJECT_SOURCE_DIR}/bench/*.cpp
       ${PROJECT_SOURCE_DIR}/examples/*.cpp ${PROJECT_SOURCE_DIR}/fuzz/*.cpp ${PROJECT_SOURCE_DIR}/fuzz/*.hpp
       ${PROJECT_SOURCE_DIR}/python/src/*.cpp ${PROJECT_SOURCE_DIR}/python/src/*.hpp)
  add_test(NAME format_check COMMAND ${CLANG_FORMAT_EXE} --dry-run --Werror ${TETHYS_FORMAT_FILES})
endif()

# The viewer in a real browser (tests/viewer: Debian's chromium and chromedriver, selenium; the
# package's geometry reader). The frame-rate check runs alone: the rate is the machine's.
if(TETHYS_BUILD_APP AND TETHYS_BUILD_PYTHON)
  set(_viewer_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python:${CMAKE_CURRENT_SOURCE_DIR}/viewer:${CMAKE_CURRENT_SOURCE_DIR}/support"
      "TETHYS_BUILD_DIR=${CMAKE_BINARY_DIR}" "TETHYS_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  add_test(NAME viewer COMMAND ${TETHYS_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
           ${CMAKE_CURRENT_SOURCE_DIR}/viewer -k "not 1001")
  add_test(NAME viewer_frame_rate COMMAND ${TETHYS_PYTHON_EXECUTABLE} -m pytest -q -s
           -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/viewer -k 1001)
  set_tests_properties(viewer viewer_frame_rate PROPERTIES LABELS viewer
                       ENVIRONMENT "${_viewer_env}" TIMEOUT 900)
  set_tests_properties(viewer_frame_rate PROPERTIES RUN_SERIAL TRUE)
endif()
