find_package(GTest CONFIG REQUIRED)

add_library(tethys_test_support STATIC support/dense_reference.cpp support/random_chain.cpp
  support/paper_systems.cpp support/spectra.cpp
  support/run_series.cpp support/scenario_text.cpp support/invariant_record.cpp
  support/reduced_dumbbell.cpp)
# White-box tests read the pipeline's private caches (src/chain/workspace.hpp).
target_include_directories(tethys_test_support PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tethys_test_support PUBLIC tethys::tethys tethys_run_io GTest::gtest)
# Every test parses GoogleTest, Eigen and the library's public headers: once, here, for all of
# them (REUSE_FROM below; docs/performance.md 6).
target_precompile_headers(tethys_test_support PRIVATE ${TETHYS_PRECOMPILED_HEADERS} <complex>
  <filesystem> <fstream> <random> <gtest/gtest.h> "${PROJECT_SOURCE_DIR}/include/tethys/dynamics.hpp"
  "${PROJECT_SOURCE_DIR}/include/tethys/simulate.hpp"
  "${PROJECT_SOURCE_DIR}/include/tethys/scenario.hpp")

# The tests, one folder and one ctest label per kind (CONTRIBUTING.md): unit (a piece against
# its definition), physics (the model against closed forms and conservation), system (the
# program and its files as a user meets them), regression (the scenarios' stored answers).
set(TETHYS_TESTS_unit chain_solve_test fuzz_replay_test geometry_test gravity_test
    input_refusal_test mass_matrix_test memory_safety_test modal_integrals_test newton_matrix_test
    profile_orbit_test run_statistics_test scenario_test section_shape_test small_cholesky_test
    tether_chart_test tether_forces_test)
set(TETHYS_TESTS_physics attitude_test body_actuators_test conservation_test cross_check_test deployment_test
    bead_tether_test continuation_test electrodynamics_test environment_test equilibrium_test
    events_test
    frequencies_test
    implicit_damping_test
    integrator_test loads_test model_changes_test modes_test offset_control_test pinned_orbit_test
    reel_control_test
    reel_latch_test reel_tension_test reentry_test reference_orbit_test tumbling_test)
set(TETHYS_TESTS_system scenario_headers_test)
set(TETHYS_TESTS_regression regression_test)
foreach(kind unit physics system regression)
  foreach(t ${TETHYS_TESTS_${kind}})
    add_executable(${t} ${kind}/${t}.cpp)
    target_link_libraries(${t} PRIVATE tethys_test_support GTest::gtest_main
                                       SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared)
    target_precompile_headers(${t} REUSE_FROM tethys_test_support)
    target_compile_definitions(${t} PRIVATE TETHYS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_test(NAME ${t} COMMAND ${t})
    set_tests_properties(${t} PROPERTIES LABELS ${kind})
  endforeach()
endforeach()
# The release of a body is a change of the model: its tests run with the others (one program).
target_sources(model_changes_test PRIVATE physics/release_test.cpp)
# The tracking law and the actuator's lag are the reels': their tests run with the reels' (one
# program).
target_sources(reel_control_test PRIVATE physics/reel_tracking_test.cpp physics/reel_lag_test.cpp)
# On/off thrusters are a body's actuators: their tests run with the others' (one program).
target_sources(body_actuators_test PRIVATE physics/thruster_pulse_test.cpp)
# Mean elements remove J_2's short-period terms: their tests run with the environment's.
# NRLMSISE-00 against its published test cases: with the environment's tests (one program).
target_sources(environment_test PRIVATE physics/mean_elements_test.cpp physics/nrlmsise00_test.cpp
  physics/space_weather_test.cpp)
# A bare tether's current and the ionosphere: with the electrodynamic tether's tests.
target_sources(electrodynamics_test PRIVATE physics/bare_tether_test.cpp)
target_sources(fuzz_replay_test PRIVATE ${PROJECT_SOURCE_DIR}/fuzz/fuzz_input.cpp)
# The longest physics runs, label long: a test's cases FILTER run as their own ctest NAME, which
# the Release pass of make test runs and the sanitizer pass (-LE long) does not; the sanitizer
# pass runs the test's other cases. Release and sanitizer times of one clean-clone run:
function(tethys_long_runs test name filter)
  get_property(excluded GLOBAL PROPERTY TETHYS_LONG_${test})  # (a test's long cases so far)
  if(excluded)
    set(excluded "${excluded}:${filter}")
  else()
    set(excluded "${filter}")
  endif()
  set_property(GLOBAL PROPERTY TETHYS_LONG_${test} "${excluded}")
  set_tests_properties(${test} PROPERTIES ENVIRONMENT "GTEST_FILTER=-${excluded}")
  add_test(NAME ${name} COMMAND ${test} --gtest_filter=${filter})
  set_tests_properties(${name} PROPERTIES LABELS "physics;long")
endfunction()
# the controlled reels' 1e-9 energy balance (15,000 s with 0.02 s outputs: 11 s, over 4 min);
tethys_long_runs(reel_tension_test reel_energy_balance ReelTension.EnergyBalanceClosesToE9OfTheWork)
# the environment's (4.5 s, 100 s): a day of a lone body under J2, BICEPS's energy along tethers
# and its balance with drag (0.5 s outputs);
tethys_long_runs(environment_test environment_energy
  "Environment.J2TurnsTheNodeAndThePerigeeAtTheSecularRates:Environment.ZonalGravityAlongTethersConservesEnergy:Environment.DragBalancesTheEnergy:Environment.J2ShiftsThePitchLibrationByTheClosedForm")
# a hundred orbits of free flight; the Lorentz force's energy balance;
tethys_long_runs(reference_orbit_test free_flight ReferenceOrbit.FreeFlightDriftGrowsLinearly)
tethys_long_runs(electrodynamics_test electrodynamics_energy
  Electrodynamics.LorentzForceBalancesTheEnergy)
# the 32 taut equilibria of Fig. 5's system (48 s under the sanitizers) and the Jacobi integral
# with 3 modes per direction (39 s): the sanitizer pass runs the other equilibrium searches and
# the 1-mode Jacobi integral, and the 3-mode terms in the dense comparisons.
tethys_long_runs(equilibrium_test fig5_equilibria Equilibrium.Fig5HasThirtyTwoTautEquilibria)
tethys_long_runs(conservation_test jacobi_three_modes
  Conservation.PinnedPlatformJacobiIntegralThreeModes)
# the electrodynamic tether's 28 days to reentry (4 s);
# a flexible chain tumbling out of the plane through its changes of chart (1.1 s, 40 s: the
# sanitizer pass runs the other tumbling cases, which change chart too) and a rigid tether
# against a lumped-mass chain over an orbit (5.6 s, 19 s).
tethys_long_runs(tumbling_test tumbling_flexible Tumbling.FlexibleChainKeepsItsInvariantsAcrossChanges)
tethys_long_runs(cross_check_test rigid_against_lumped CrossCheck.RigidTetherAgainstLumpedMassChain)
# a free platform's energy and angular momentum over an orbit, circular and elliptic (0.4 s,
# 22 s with g++'s sanitizers, twice that with clang's: the pinned platform's run in both
# passes), a free platform deploying through slack (0.4 s, 11 s) and `auto` switching by
# stiffness (0.4 s, 11 s; its fallback on a failed step runs in both).
# a bead tether's energy balance through slack, undamped, damped and in drag, its axial and
# transverse frequencies at four and two bead counts, a snap along 200 beads and a light line's
# explicit and implicit runs (7 s in all);
tethys_long_runs(bead_tether_test bead_tether_runs
  "BeadTether.ConservesEnergyAndMomentum:BeadTether.*FrequencyIsTheChainsAndConvergesToTheString:BeadTether.SnapLoadsAreTheStringsClosedForm:BeadTether.ImplicitRunFollowsTheExplicitOne")
tethys_long_runs(conservation_test free_platform_conservation
  "Conservation.FreePlatformCircularOrbit:Conservation.FreePlatformEllipticOrbit")
tethys_long_runs(deployment_test free_platform_slack
  Deployment.FreePlatformDeploymentThroughSlackConservesMassAndAngularMomentum)
tethys_long_runs(integrator_test auto_by_stiffness
  Integrator.AutoSwitchesWhereTheExplicitStepsAreHeldByStability)
tethys_long_runs(scenario_headers_test edt_reentry ScenarioHeaders.EdtDeorbitQuotesItsReentry)
# Three deployment scenarios' headers end to end (under 1 s together; 7 s to 18 s each under the
# sanitizers, which run the other headers: they load, compile and integrate as these do), the
# split runs across a cut within a tether and a release against the unsplit ones (9 s and 7 s;
# the continuation test splits runs in both passes) and a free platform's retrieval by its
# offset drive (9 s; the offset control's tests drive offsets in both passes).
tethys_long_runs(scenario_headers_test deployment_headers
  "ScenarioHeaders.DeployHoldRetrieveQuotesItsPhases:ScenarioHeaders.StationarySpoolDeploymentQuotesItsDeployment:ScenarioHeaders.ThrusterAssistedDeploymentQuotesItsPhases")
tethys_long_runs(model_changes_test split_across_changes
  "Cut.ARunSplitAfterACutWithinEqualsTheUnsplitRun:Release.ARunSplitAcrossAReleaseEqualsTheUnsplitRun")
tethys_long_runs(deployment_test free_platform_retrieval
  Deployment.FreePlatformRetrievalWithOffsetDrive)
# An elastic end stop's convergence to the tie-off over its stiffnesses and a passive brake's
# energy balance (7 s and 5.5 s under the sanitizers, which run the reel ends' and latches'
# other cases), and a linear deployment's angular momentum across its stop (6.4 s; the
# deployment's other cases run in both).
tethys_long_runs(reel_latch_test reel_end_and_brake_balance
  "ReelEnd.AnElasticEndStopConvergesToTheTieOff:ReelLatch.ThePassiveBrakesWorkBalancesTheEnergy")
tethys_long_runs(deployment_test linear_deployment_stop
  Deployment.LinearDeploymentConservesAngularMomentumAcrossTheStop)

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
    add_executable(${t} system/${t}.cpp)
    target_link_libraries(${t} PRIVATE tethys_cli_support GTest::gtest_main)
    target_compile_definitions(${t} PRIVATE TETHYS_EXE="$<TARGET_FILE:tethys_app>"
                                            TETHYS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(${t} tethys_app)
    add_test(NAME ${t} COMMAND ${t})
    set_tests_properties(${t} PROPERTIES LABELS system)
  endforeach()
endif()

# The hot path allocates nothing: the test replaces the C library's allocation functions (see
# its header), which the sanitizers' runtime replaces too: not in a sanitizer build (what it
# checks does not change there; the Release pass runs it).
if(NOT TETHYS_SANITIZE)
  add_executable(no_malloc_test unit/no_malloc_test.cpp)
  target_link_libraries(no_malloc_test PRIVATE tethys_test_support GTest::gtest_main)
  target_precompile_headers(no_malloc_test REUSE_FROM tethys_test_support)
  add_test(NAME no_malloc_test COMMAND no_malloc_test)
  set_tests_properties(no_malloc_test PROPERTIES LABELS unit)
endif()

# The installed package (find_package(tethys CONFIG)) used by a separate project, examples/embed.
add_test(NAME install_consumer COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
  -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${PROJECT_BINARY_DIR}/install_consumer
  "-DPYTHON_SITE=$<$<BOOL:${TETHYS_BUILD_PYTHON}>:${TETHYS_PYTHON_INSTALL_DIR}>"
  -DPYTHON=${TETHYS_PYTHON_EXECUTABLE}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS "system;install")

# Formatting is enforced: every tracked C++ file must be clang-format clean.
find_program(CLANG_FORMAT_EXE NAMES clang-format clang-format-14)
if(CLANG_FORMAT_EXE)
  file(GLOB_RECURSE TETHYS_FORMAT_FILES ${PROJECT_SOURCE_DIR}/src/*.cpp ${PROJECT_SOURCE_DIR}/src/*.hpp
       ${PROJECT_SOURCE_DIR}/include/*.hpp ${PROJECT_SOURCE_DIR}/apps/*.cpp ${PROJECT_SOURCE_DIR}/tests/*.cpp
       ${PROJECT_SOURCE_DIR}/tests/*.hpp ${PROJECT_SOURCE_DIR}/bench/*.cpp
       ${PROJECT_SOURCE_DIR}/examples/*.cpp ${PROJECT_SOURCE_DIR}/fuzz/*.cpp ${PROJECT_SOURCE_DIR}/fuzz/*.hpp
       ${PROJECT_SOURCE_DIR}/python/src/*.cpp ${PROJECT_SOURCE_DIR}/python/src/*.hpp)
  add_test(NAME format_check COMMAND ${CLANG_FORMAT_EXE} --dry-run --Werror ${TETHYS_FORMAT_FILES})
  set_tests_properties(format_check PROPERTIES LABELS "system;lint")
endif()

# The linters (label lint, the Release pass): pyflakes over the Python (Debian's
# python3-pyflakes, installed by make test's dependencies), ESLint over the viewer's JavaScript
# (viewer/package-lock.json), every (T n) the code and the documents cite defined in
# docs/theory.md, and no include of src/ running back up its layers (docs/architecture.md).
if(TETHYS_BUILD_PYTHON)  # (the package's interpreter, /usr/bin/python3 on Debian)
  add_test(NAME python_lint COMMAND ${TETHYS_PYTHON_EXECUTABLE} -m pyflakes
    ${PROJECT_SOURCE_DIR}/python/tethys ${PROJECT_SOURCE_DIR}/python/tests
    ${PROJECT_SOURCE_DIR}/python/examples ${PROJECT_SOURCE_DIR}/scripts ${PROJECT_SOURCE_DIR}/bench
    ${PROJECT_SOURCE_DIR}/tests/viewer ${PROJECT_SOURCE_DIR}/tests/support)
  add_test(NAME theory_refs COMMAND ${TETHYS_PYTHON_EXECUTABLE}
    ${PROJECT_SOURCE_DIR}/scripts/check_theory_refs.py ${PROJECT_SOURCE_DIR})
  add_test(NAME layers COMMAND ${TETHYS_PYTHON_EXECUTABLE}
    ${PROJECT_SOURCE_DIR}/scripts/check_layers.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_lint theory_refs layers PROPERTIES LABELS "system;lint")
endif()
if(TETHYS_BUILD_APP)
  add_test(NAME viewer_lint COMMAND ${PROJECT_SOURCE_DIR}/viewer/node_modules/.bin/eslint
           --max-warnings 0 .
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/viewer)
  set_tests_properties(viewer_lint PROPERTIES LABELS "system;lint")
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
