// One fuzz input through everything a user's text reaches: the scenario reader, `--set`
// overrides, compile, the initial state (`initial: equilibrium` among them), one state
// derivative and a few integrator steps with their output rows. Shared by the libFuzzer target
// (scenario_fuzzer.cpp, `make fuzz`) and the unit test that replays the corpus and every crash
// found (tests/unit/fuzz_replay_test.cpp, `make test`).
//
// Input format: lines at the start of the form "--set PATH=VALUE" are overrides; the rest is the
// scenario's YAML text, up to a line "--- state.json ---" after which, if there is one, comes a
// state file (docs/scenario.md "Continuing a run") that the scenario's run then continues from
// for a few steps.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace tethys::fuzz {

enum class Outcome {
  kAccepted,   // read, compiled, evaluated, integrated a few steps
  kRefused,    // refused with a located ScenarioError or a StateFileError (exit 2)
  kUnexpected  // any other exception: the program would exit 1 without a location (a bug)
};

/// Runs one input; `what` receives the message of a refusal or an unexpected exception.
Outcome runInput(const uint8_t* data, size_t size, std::string* what = nullptr);

}  // namespace tethys::fuzz
