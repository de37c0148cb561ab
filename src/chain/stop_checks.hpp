// The checks that stop a run (private to the library): what makes a state inadmissible besides
// an integrator's failure.
#pragma once

#include <string>

#include "tethys/model.hpp"

namespace tethys::detail {

/// After every step: an empty string if the state is admissible, or the reason: a non-finite
/// state, or a slack tether (strain <= 0 at one of ModalIntegrals::numProbes() points) that has
/// no tension-only model. (A controlled reel's range ends at its end stops, events that lock it
/// there: docs/theory.md 5.5.)
std::string stateProblem(const Model& model, double t, const double* y);

}  // namespace tethys::detail
