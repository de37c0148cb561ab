// Names of the state's entries (state_names.hpp).
#include "compile/state_names.hpp"

namespace tethys::detail {

std::string modalName(const ModalIntegrals& mi, int i) {
  for (int j = 0; j < mi.nx; ++j)
    if (mi.modeX(j) == i) return "long" + std::to_string(j + 1);
  for (int j = 0; j < mi.ny; ++j)
    if (mi.modeY(j) == i) return "inplane" + std::to_string(j + 1);
  for (int j = 0; j < mi.nz; ++j)
    if (mi.modeZ(j) == i) return "outplane" + std::to_string(j + 1);
  return "mode" + std::to_string(i + 1);
}

std::string stateEntryName(const Model& model, int i) {
  const auto in = [i](const StateSlice& s) { return i >= s.start && i < s.end(); };
  for (const LinkModel& lm : model.links) {
    const LinkLayout& L = lm.layout;
    const auto named = [&](const std::string& what) { return lm.name + "." + what; };
    const auto axis = [&](const StateSlice& s, const char* what) {
      return named(std::string(what) + "_" + "xyz"[i - s.start]);
    };
    if (in(L.root_position)) return axis(L.root_position, "root_deviation");
    if (in(L.root_velocity)) return axis(L.root_velocity, "root_velocity_deviation");
    if (in(L.attitude)) {
      if (lm.isTether()) return named(i == L.attitude.start ? "pitch" : "roll");
      return named(std::string("quat_") + "wxyz"[i - L.attitude.start]);
    }
    if (in(L.angular_rate)) {
      if (lm.isTether()) return named(i == L.angular_rate.start ? "pitch_rate" : "roll_rate");
      return axis(L.angular_rate, "omega");
    }
    if (in(L.modal)) return named(modalName(lm.tether.modal(), i - L.modal.start));
    if (in(L.modal_rate))
      return named(modalName(lm.tether.modal(), i - L.modal_rate.start) + "_rate");
    for (const auto& [slice, what] : {std::pair{&L.bead_offset, "bead"},  // (theory.md 15)
                                      std::pair{&L.bead_velocity, "bead_velocity"}})
      if (in(*slice))
        return named(std::string(what) + std::to_string((i - slice->start) / 3 + 1) + "_" +
                     "xyz"[(i - slice->start) % 3]);
    if (in(L.reel_length)) return named("reel_length");
    if (in(L.reel_rate)) return named("reel_rate");
    if (in(L.reel_integral)) return named("reel_integral");
    if (in(L.reel_held)) return named("reel_held_command");
    if (in(L.reel_lagged)) return named("reel_lagged_command");
    if (in(L.pulse_end)) {  // (the pulsed thrusters in order, T 80a)
      int j = i - L.pulse_end.start;
      for (const ThrusterSpec& th : lm.rigid.thrusters)
        if (th.pulsed() && j-- == 0) return named("pulse_end_" + th.name);
    }
    if (in(L.offset)) return axis(L.offset, "offset");
    if (in(L.offset_rate)) return axis(L.offset_rate, "offset_rate");
    if (in(L.chart)) return axis(L.chart, "chart");
    const ReferenceLayout& R = L.part_reference;
    for (const StateSlice& s : {R.position, R.velocity, R.epoch})
      if (in(s)) return named("reference orbit");
  }
  const PinnedOrbitLayout& pin = model.pinned_orbit;
  if (in(pin.position) || in(pin.velocity)) return "pinned orbit";
  const ReferenceLayout& R = model.reference;
  for (const StateSlice& s :
       {R.position, R.velocity, R.epoch, R.energy_offset, R.angular_momentum_offset})
    if (in(s)) return "reference orbit";
  return "state entry " + std::to_string(i);
}

int stateEntryLink(const Model& model, int i) {
  const auto in = [i](const StateSlice& s) { return i >= s.start && i < s.end(); };
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkLayout& L = model.links[k].layout;
    for (const StateSlice& s :
         {L.root_position, L.root_velocity, L.attitude, L.angular_rate, L.modal, L.modal_rate,
          L.reel_length, L.reel_rate, L.reel_integral, L.reel_held, L.reel_lagged, L.pulse_end,
          L.offset, L.offset_rate, L.chart})
      if (in(s)) return k;
  }
  return -1;
}

}  // namespace tethys::detail
