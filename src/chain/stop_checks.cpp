// The checks that stop a run (stop_checks.hpp).
#include "chain/stop_checks.hpp"
#include "compile/compile.hpp"

#include <cmath>
#include <sstream>

#include "mechanics/links.hpp"

namespace tethys::detail {

std::string stateProblem(const Model& model, double t, const double* y) {
  for (int i = 0; i < model.stateSize(); ++i)
    if (!std::isfinite(y[i])) return "the state is not finite (index " + std::to_string(i) + ")";
  for (const LinkModel& lm : model.links) {
    if (lm.kind != LinkKind::kTether) continue;  // (a bead tether is tension-only)
    const ModalIntegrals& mi = lm.tether.modal();
    if (!lm.tether.tension_only && mi.nf() > 0) {
      // Eq. (18) assumes a taut tether: stop where the strain is not positive somewhere.
      const double l = tetherLength(lm, t, y).value;
      int at = 0;
      const double eps = detail::minProbeStrain(mi, lm.layout.modal.of(y), l, &at);
      if (eps <= 0.0) {
        std::ostringstream s;
        s << "tether '" << lm.name << "' went slack (strain " << eps
          << " at x/l = " << ModalIntegrals::probeXi(at)
          << "): eq. (18) assumes a taut tether; set tension_only: true on it to simulate slack "
             "episodes";
        return s.str();
      }
    }
  }
  return {};
}

}  // namespace tethys::detail
