// `tethys modes SCENARIO --length-sweep LINK:FROM:TO:COUNT -o DIR`: the natural modes of the
// system with one tether frozen at COUNT lengths from FROM to TO metres (geometric spacing), each
// linearized at its relative equilibrium (docs/theory.md 12.4): the designer's plot of the
// frequencies of a deploying tether against its length, as DIR/modes_vs_length.csv and
// DIR/frequencies_vs_length.png.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "run/run_results.hpp"
#include "tethys/limits.hpp"
#include "tethys/modes.hpp"

namespace tethys::app {

namespace {

struct Sweep {
  std::string link;
  double from = 0.0, to = 0.0;  // [m]
  int count = 0;
};

// LINK:FROM:TO:COUNT, every part checked (the text is the user's).
bool parseSweep(const std::string& text, Sweep& s, std::string& why) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ':');) parts.push_back(part);
  if (parts.size() != 4) {
    why = "expected LINK:FROM_M:TO_M:COUNT, e.g. tether:200:20000:30";
    return false;
  }
  s.link = parts[0];
  try {
    size_t used = 0;
    s.from = std::stod(parts[1], &used);
    if (used != parts[1].size()) throw std::invalid_argument("");
    s.to = std::stod(parts[2], &used);
    if (used != parts[2].size()) throw std::invalid_argument("");
    s.count = std::stoi(parts[3], &used);
    if (used != parts[3].size()) throw std::invalid_argument("");
  } catch (const std::exception&) {
    why = "FROM and TO are lengths in metres and COUNT a whole number";
    return false;
  }
  if (!(s.from > 0.0) || !(s.to > s.from) || !(s.to <= limits::kMaxLengthScale)) {
    why =
        "the lengths must be 0 < FROM < TO <= 1e8 m (a tether's longest, docs/scenario.md "
        "\"Limits\")";
    return false;
  }
  if (s.count < 2 || s.count > 200) {
    why = "COUNT must be 2 to 200";
    return false;
  }
  return true;
}

}  // namespace

int modesSweepCommand(const std::string& scenario_path, const std::string& out_dir,
                      const std::vector<std::string>& sets, const std::string& sweep_text,
                      bool figure) {
  Sweep sweep;
  std::string why;
  if (!parseSweep(sweep_text, sweep, why)) {
    std::cerr << "tethys modes: --length-sweep " << sweep_text << ": " << why << "\n";
    return kExitBadInput;
  }
  std::string name;
  {  // The link must be a tether of the scenario with a prescribed length.
    Prepared base;
    if (!prepare(scenario_path, sets, base) || !oneChain(base, "modes")) return kExitBadInput;
    const LinkModel* found = nullptr;
    for (const LinkModel& lm : base.model.links)
      if (lm.name == sweep.link) found = &lm;
    if (!found || !found->isTether() || found->tether.controlledReel()) {
      std::cerr << "tethys modes: --length-sweep: '" << sweep.link
                << "' is not a tether of the scenario with a prescribed length\n";
      return kExitBadInput;
    }
    name = base.model.name;
  }
  std::printf(
      "scenario %s: %s, natural modes with %s frozen at %d lengths from %g to %g m, each "
      "at its relative equilibrium (theory.md 12.4)\n",
      name.c_str(), scenario_path.c_str(), sweep.link.c_str(), sweep.count, sweep.from, sweep.to);
  std::string csv =
      "link,length_m,mode,frequency_rad_s,frequency_over_n,growth_rate_1_s,"
      "damping_ratio,dominant\n";
  int failed = 0;
  for (int i = 0; i < sweep.count; ++i) {
    const double length =
        sweep.from * std::pow(sweep.to / sweep.from, double(i) / (sweep.count - 1));
    char length_set[160];
    std::snprintf(length_set, sizeof length_set,
                  "links.%s.tether.length={profile: constant, length_m: %.17g}", sweep.link.c_str(),
                  length);
    std::vector<std::string> at = sets;
    at.emplace_back(length_set);
    at.emplace_back("initial=equilibrium");
    Prepared p;
    if (!prepare(scenario_path, at, p)) {  // (the reason is printed)
      ++failed;
      char row[128];
      std::snprintf(row, sizeof row, "%s,%.17g,,,,,,no equilibrium\n", sweep.link.c_str(), length);
      csv += row;
      continue;
    }
    const double n = p.model.orbit.meanMotion();
    const Linearization lin = linearize(p.model, 0.0, p.y0);
    const std::vector<Mode> modes = naturalModes(lin);
    std::string line;
    int k = 0;
    for (const Mode& m : modes) {
      if (std::abs(m.eigenvalue) <= 1e-4 * n) continue;  // (neutral: theory.md 12.4, T 55)
      ++k;
      char row[256];
      std::snprintf(row, sizeof row, "%s,%.17g,%d,%.17g,%.17g,%.17g,%.17g,%s\n", sweep.link.c_str(),
                    length, k, m.frequency, m.frequency / n, m.growth_rate, m.damping_ratio,
                    lin.participantName(m.dominant).c_str());
      csv += row;
      if (k <= 6 && m.frequency > 0.0) {
        char item[96];
        std::snprintf(item, sizeof item, "%s%s %.4g n", line.empty() ? "" : ", ",
                      lin.participantName(m.dominant).c_str(), m.frequency / n);
        line += item;
      }
    }
    std::printf("%10.1f m: %s\n", length, line.c_str());
  }
  if (failed)
    std::printf("%d of %d lengths without an equilibrium (rows marked in the CSV)\n", failed,
                sweep.count);
  if (out_dir.empty()) return failed ? kExitStopped : kExitOk;
  if (const int rc = writeOutput("modes", out_dir, "modes_vs_length.csv", csv)) return rc;
  if (figure)
    if (const int rc = drawFigures("modes", "plot_modes.py", out_dir)) return rc;
  return failed ? kExitStopped : kExitOk;
}

}  // namespace tethys::app
