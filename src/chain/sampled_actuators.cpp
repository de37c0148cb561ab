// The actuators a flight computer samples (docs/theory.md 5.3, 5.8): the sample periods of the
// model, and the on/off thrusters' pulses (T 80a), fixed at each sample from the command then.
#include "chain/passes.hpp"
#include "mechanics/body_actuators.hpp"

namespace tethys::detail {

std::vector<double> samplePeriods(const Model& model) {
  std::vector<double> out;
  for (const LinkModel& lm : model.links) {
    if (lm.isTether() && lm.tether.sampledLaw()) out.push_back(lm.tether.reel.law.sample_period);
    if (lm.isTether()) continue;
    for (const ThrusterSpec& th : lm.rigid.thrusters)
      if (th.pulsed()) out.push_back(th.pulse_period);
  }
  return out;
}

bool sampleThrusters(const Model& model, Workspace& ws, double t, double* y) {
  bool any = false;
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    if (lm.isTether() || lm.layout.pulse_end.empty()) continue;
    double* pulse_end = lm.layout.pulse_end.of(y);
    int j = 0;
    for (size_t i = 0; i < lm.rigid.thrusters.size(); ++i) {
      const ThrusterSpec& th = lm.rigid.thrusters[i];
      if (!th.pulsed()) continue;
      if (isSampleTime(t, th.pulse_period)) {
        if (!any) {  // (the commands at (t, y), once: the schedules', then the law's)
          computePositions(model, ws, t, y);
          computeVelocities(model, ws, y);
          applyControl(model, ws);
          any = true;
        }
        pulse_end[j] = t + pulseOnTime(th, ws.data().commands[k].thrust[i]);
      }
      ++j;
    }
  }
  return any;
}

void pulseEndsAfter(const Model& model, double t, const double* y, std::vector<double>& out) {
  for (const LinkModel& lm : model.links)
    for (int j = 0; j < lm.layout.pulse_end.size; ++j)
      if (lm.layout.pulse_end.of(y)[j] > t) out.push_back(lm.layout.pulse_end.of(y)[j]);
}

}  // namespace tethys::detail
