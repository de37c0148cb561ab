#include "steppers.hpp"

namespace tethys::detail {

int rhs(realtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<RhsData*>(user);
  const ProfileSide side = t >= d->segment_end - breakpointTolerance(d->segment_end)
                               ? ProfileSide::kBefore
                               : ProfileSide::kAfter;
  const bool finite = evaluateDerivative(*d->model, *d->ws, t, N_VGetArrayPointer(y),
                                         N_VGetArrayPointer(ydot), side);
  return finite ? 0 : 1;  // recoverable: the integrator retries with a smaller step
}

// ARKODE's own messages are not printed: every failure is reported through its flag.
void silentErrors(int, const char*, const char*, char*, void*) {}

}  // namespace tethys::detail
