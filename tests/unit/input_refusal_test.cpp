// Input that must be refused, with its location (file:line:column, or the --set argument it came
// from) and key: cases an outside review found accepted silently, or rejected with exit 1 and no
// location, or that asked for unbounded work (docs/scenario.md, "Limits").
#include <gtest/gtest.h>

#include "../support/scenario_text.hpp"
#include "tethys/model.hpp"
#include "tethys/scenario.hpp"

namespace tethys {
namespace {

using testing::errorOf;
const std::string& kGood = testing::kGoodScenario;
const auto& edit = testing::editGoodScenario;

struct Case {
  std::string what, text;
  std::vector<std::string> sets;
  std::string message, location;
};

// Each case is refused with its message and at its location.
void expectRefused(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    const std::string e = errorOf(c.text, c.sets);
    EXPECT_NE(e.find(c.message), std::string::npos) << c.what << ": " << e;
    EXPECT_NE(e.find(c.location), std::string::npos) << c.what << ": " << e;
  }
}

// `text` with its first `from` replaced by `to`.
std::string replaceOnce(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return text.replace(p, from.size(), to);
}

TEST(InputRefusal, EachIsRefusedWithItsLocation) {
  const std::vector<Case> cases = {
      {"complex key", edit("name: t\n", "name: t\n[a, b]: 1\n"), {}, "plain name", "case.yaml:2:1"},
      {"set into a scalar",
       kGood,
       {"orbit.altitude_km.x=1"},
       "is a value, not a section",
       "--set orbit.altitude_km.x=1"},
      {"1000 modes",
       edit("longitudinal: 1,", "longitudinal: 1000,"),
       {},
       "in [0, 10]",
       "case.yaml:12:"},
      {"1e9 modes",
       edit("longitudinal: 1,", "longitudinal: 1e9,"),
       {},
       "in [0, 10]",
       "case.yaml:12:"},
      {"non-UTF-8 name",
       edit("name: t\n", "name: \xff\xfe\n"),
       {},
       "output directory",
       "case.yaml:1:"},
      {"bad --set value",
       kGood,
       {"links.tether.tether.ea_n=-5"},
       "EA",
       "--set links.tether.tether.ea_n=-5"},
      {"duplicate key",
       edit("      mass_kg: 90000\n", "      mass_kg: 500\n      mass_kg: -1\n"),
       {},
       "given twice",
       "case.yaml:7:7"},
      {"second document", kGood + "---\nname: u\n", {}, "one YAML document", "case.yaml:"},
      {"quoted number", edit("mass_kg: 90000", "mass_kg: '90000'"), {}, "quoted", "case.yaml:6:"},
      {"set a whole link", kGood, {"links.station=5"}, "key by key", "--set links.station=5"},
      {"unknown key by --set",
       kGood,
       {"links.tether.tether.ea_N=5"},
       "unknown key 'ea_N'",
       "--set links.tether.tether.ea_N=5"},
      {"unknown section by --set",
       kGood,
       {"links.tether.tethr.damping=0"},
       "unknown key 'tethr'",
       "--set links.tether.tethr.damping=0"},
      {"38 GB of output",
       edit("duration_s: 100", "duration_s: 100\n  output_interval_s: 1e-6"),
       {},
       "rows",
       "case.yaml:19:"},
      {"1e12 Hz offset",
       edit("attachment: {offset_m: [1, 1, 1]}",
            "attachment: {profile: sinusoidal, mean_m: [1, 1, 1], amplitude_m: [0.1, 0, 0], "
            "frequency_hz: 1e12}"),
       {},
       "integrator steps",
       "case.yaml:14:"},
      {"mu zero",
       edit("first_link: pinned}", "first_link: pinned, mu_m3_s2: 0}"),
       {},
       "gravitational parameter",
       "case.yaml:2:"},
      {"mu negative",
       kGood,
       {"orbit.mu_m3_s2=-4e14"},
       "gravitational parameter",
       "--set orbit.mu_m3_s2=-4e14"},
      {"altitude 1e300",
       edit("altitude_km: 289", "altitude_km: 1e300"),
       {},
       "semi-major axis",
       "case.yaml:2:"},
      {"path traversal",
       edit("name: t\n", "name: ../../escaped\n"),
       {},
       "output directory",
       "case.yaml:1:7"},
      {"comma in a link name", edit("name: sub", "name: 'a,b'"), {}, "link name", "case.yaml:15:"},
      {"mass 1e300", edit("mass_kg: 500", "mass_kg: 1e300"), {}, "mass", "case.yaml:16:"},
      {"length 1e300", edit("length_m: 20000", "length_m: 1e300"), {}, "length", "case.yaml:13:"},
      {"quoted boolean",
       kGood,
       {"links.tether.tether.tension_only='true'"},
       "true or false",
       "--set links.tether.tether.tension_only='true'"},
  };
  expectRefused(cases);
}

// The good scenario with a controlled reel (lines 14-21 of case.yaml): `mode_and_keys` replaces
// its contents after "reel:".
std::string withReel(const std::string& mode_and_keys) {
  return edit("      length: {profile: constant, length_m: 20000}\n",
              "      length: {profile: constant, length_m: 20000}\n      reel:\n" + mode_and_keys);
}
const std::string kRateReel =
    "        mode: rate\n"
    "        max_length_m: 20000\n"
    "        min_length_m: 150\n"
    "        law: {type: exponential_rate, rate_constant: 0.25, final_length_m: 200,\n"
    "              pitch_gain: 0.5, pitch_rate_gain: 1.0}\n";
const std::string kTensionReelNoLaw =
    "        mode: tension\n"
    "        max_length_m: 25000\n";
const std::string kBrakeCapstan = "        brake: capstan\n";
const std::string kCapstan =
    "        capstan: {unwinding_tension_n: 0.01, friction_coefficient: 0.2, wraps: 2,\n"
    "                  core_radius_m: 0.05, outer_radius_m: 0.15}\n";
const std::string kTensionReel =
    "        mode: tension\n"
    "        max_length_m: 25000\n"
    "        min_tension_n: 0.1\n"
    "        law: {type: linear_tension, commanded_length: 20000, length_gain: 4,\n"
    "              rate_gain: 3, pitch_gain: 1}\n";

// A controlled reel's refusals (theory.md 5.1-5.3): a law without its gains, a limit that
// contradicts another, a law of the other mode, a key of the other mode.
// States outside the model's validity (limits::kMinTetherLength, kMaxInitialStrain), each with
// its quantity and limit: a 1 um tether, an initial stretch of 1e4 m on 20 km (strain 0.5, at
// xi = 0 where the one linear mode's strain is), and a tether turning at 1e5 deg/s (its pull,
// omega^2 l (m_r + rho l / 2) / EA, is 5e8). At the edge, a turn of 1 deg/s (strain 0.05) is
// accepted.
TEST(InputRefusal, StatesOutsideTheModelAreRefused) {
  const std::string tether = "      length: {profile: constant, length_m: 20000}\n";
  const std::string initial = tether + "    initial: ";
  expectRefused({
      {"1 um tether",
       edit("length_m: 20000}", "length_m: 1.0e-6}"),
       {},
       "length must stay at least 0.01 m",
       "case.yaml:13:15"},
      {"stretch of 1e4 m",
       edit(tether, initial + "{longitudinal_m: [1.0e4]}\n"),
       {},
       "the initial strain of tether 'tether' is 0.5 at x/l = 0; eq. (18) is a law for small "
       "strains: at most 0.1",
       "case.yaml:14:31"},
      {"1e5 deg/s",
       edit(tether, initial + "{pitch_rate_deg_s: 1.0e5}\n"),
       {},
       "tether 'tether' turning at 100000 deg/s would pull itself to a strain of about 5.4",
       "case.yaml:14:33"},
  });
  EXPECT_EQ(errorOf(edit(tether, initial + "{pitch_rate_deg_s: 1}\n")), "");
}

// Events (docs/scenario.md "Events"), each refused at its place.
// A bead tether (theory.md 15): its keys, and what its model does not hold yet (15.6).
TEST(InputRefusal, BeadTethersAreRefusedWithTheirLocation) {
  const std::string modes = "      modes: {longitudinal: 1, in_plane: 1, out_of_plane: 1}\n";
  const std::string beads = edit(modes, "      model: beads\n      beads: 10\n");
  auto bead = [&](const std::string& from, const std::string& to) {
    return replaceOnce(beads, from, to);
  };
  expectRefused({
      {"an unknown model",
       edit(modes, "      model: rods\n"),
       {},
       "unknown tether model 'rods'",
       "case.yaml:12:14"},
      {"modes as well",
       edit(modes, "      model: beads\n      beads: 4\n" + modes),
       {},
       "a bead tether has no assumed modes",
       "case.yaml:14:14"},
      {"beads without the model",
       edit(modes, "      beads: 4\n"),
       {},
       "'beads' goes with 'model: beads'",
       "case.yaml:12:14"},
      {"no bead", bead("beads: 10", "beads: 0"), {}, "at least one bead", "case.yaml:13:14"},
      {"too many beads",
       bead("beads: 10", "beads: 501"),
       {},
       "at most 500 beads",
       "case.yaml:13:14"},
      {"a deploying length",
       bead("{profile: constant, length_m: 20000}",
            "{profile: linear, from_m: 1000, to_m: 2000, duration_s: 100}"),
       {},
       "a bead tether's length is constant",
       "case.yaml:14:15"},
      {"a current",
       bead("      length:", "      current: 0.8\n      length:"),
       {},
       "a current along a bead tether",
       "case.yaml:14:"},
      {"modal initial values",
       bead("    attachment:", "    initial: {longitudinal_m: [1]}\n    attachment:"),
       {},
       "no modal coordinates",
       "case.yaml:15:31"},
      {"a cut",
       beads + "events:\n  - {name: c, time_s: 1, actions: [{cut: {tether: tether, at_xi: 0}}]}\n",
       {},
       "takes no changes of the model",
       "case.yaml:22:36"},
  });
}

TEST(InputRefusal, EventsAreRefusedWithTheirLocation) {
  auto with = [](const std::string& event) { return kGood + "events:\n  - " + event + "\n"; };
  expectRefused({
      {"a bad comparison",
       with("{name: a, when: \"tether.length_m => 3\", actions: [stop]}"),
       {},
       "unknown comparison '=>'",
       "case.yaml:21:"},
      {"two triggers",
       with("{name: a, time_s: 3, when: \"tether.length_m >= 3\", actions: []}"),
       {},
       "give one trigger: time_s, when or after",
       "case.yaml:21:"},
      {"no such column",
       with("{name: a, when: \"tether.lenght_m >= 3\", actions: [stop]}"),
       {},
       "no column 'tether.lenght_m' in this run's time series",
       "case.yaml:21:"},
      {"an unknown action",
       with("{name: a, time_s: 3, actions: [explode]}"),
       {},
       "expected stop, {lock: TETHER}, {unlock: TETHER}, {set: {links.NAME.KEY: VALUE}}, "
       "{release: BODY} or {cut: {tether: TETHER, at_xi: X}}, got 'explode'",
       "case.yaml:21:"},
      {"a cut of a piece of a tether cut within",
       with("{name: a, time_s: 3, actions: [{cut: {tether: tether, at_xi: 0.5}}, "
            "{cut: {tether: tether_tip_piece, at_xi: 0.5}}]}"),
       {},
       "tether 'tether_tip_piece' was cut already",
       "case.yaml:21:"},
      {"a cut beyond the tether",
       with("{name: a, time_s: 3, actions: [{cut: {tether: tether, at_xi: 2}}]}"),
       {},
       "must be in [0, 1]",
       "case.yaml:21:"},
      {"a release of a tether",
       with("{name: a, time_s: 3, actions: [{release: tether}]}"),
       {},
       "is a tether: release names the body at its tip",
       "case.yaml:21:"},
      {"no such event",
       with("{name: a, after: {event: b}, actions: [stop]}"),
       {},
       "no event named 'b'",
       "case.yaml:21:"},
      {"a lock of a body",
       with("{name: a, time_s: 3, actions: [{lock: sub}]}"),
       {},
       "'sub' is not a tether of the model",
       "case.yaml:21:"},
      {"a set of a value fixed for the run",
       with("{name: a, time_s: 3, actions: [{set: {links.tether.tether.damping: 0.1}}]}"),
       {},
       "'tether.damping' is not a value that may change during a run",
       "case.yaml:21:"},
      {"a set of a reel's key on a prescribed length",
       with("{name: a, time_s: 3, actions: [{set: {links.tether.tether.reel.max_rate_m_s: 1}}]}"),
       {},
       "the key belongs to a reel in mode: rate",
       "case.yaml:21:"},
      {"a set that is not a path",
       with("{name: a, time_s: 3, actions: [{set: {tether.reel.max_rate_m_s: 1}}]}"),
       {},
       "expected a path links.NAME.KEY",
       "case.yaml:21:"},
      {"a set of no link",
       with("{name: a, time_s: 3, actions: [{set: {links.rope.tether.current.current_a: 1}}]}"),
       {},
       "no link named 'rope'",
       "case.yaml:21:"},
  });
  EXPECT_EQ(errorOf(with("{name: a, when: \"tether.length_m crosses 3 upward\", once: false, "
                         "actions: []}")),
            "");
}

TEST(InputRefusal, ReelsAreRefusedWithTheirLocation) {
  const std::vector<Case> cases = {
      {"law without its gain",
       withReel(replaceOnce(kRateReel, " pitch_rate_gain: 1.0", "")),
       {},
       "pitch_rate_gain",
       "case.yaml:18:"},
      {"tension law without its rate gain",
       withReel(replaceOnce(kTensionReel, "rate_gain: 3, ", "")),
       {},
       "rate_gain",
       "case.yaml:18:"},
      {"law of the other mode",
       withReel(replaceOnce(kTensionReel,
                            "mode: tension\n        max_length_m: 25000\n        "
                            "min_tension_n: 0.1\n",
                            "mode: rate\n        max_length_m: 25000\n")),
       {},
       "mode: tension",
       "case.yaml:17:"},
      {"brake range upside down",
       withReel(kTensionReel),
       {"links.tether.tether.reel.max_tension_n=0.01"},
       "at least min_tension_n",
       "--set links.tether.tether.reel.max_tension_n=0.01"},
      {"final length outside the reel",
       withReel(replaceOnce(kRateReel, "final_length_m: 200", "final_length_m: 100")),
       {},
       "within the reel's range",
       "case.yaml:18:"},
      {"commanded length beyond the reel",
       withReel(replaceOnce(kTensionReel, "commanded_length: 20000", "commanded_length: 30000")),
       {},
       "within the reel's range",
       "case.yaml:18:"},
      {"servo key on a tension reel",
       withReel(kTensionReel + "        servo_time_constant_s: 5\n"),
       {},
       "servo_time_constant_s",
       "case.yaml:20:"},
      {"unknown mode",
       withReel(replaceOnce(kRateReel, "mode: rate", "mode: torque")),
       {},
       "unknown reel mode",
       "case.yaml:15:"},
      {"a reel whose length is a profile",
       replaceOnce(withReel(kRateReel), "{profile: constant, length_m: 20000}",
                   "{profile: linear, from_m: 20000, to_m: 200, duration_s: 100}"),
       {},
       "constant length_m",
       "case.yaml:13:"},
      {"negative spool mass",
       withReel(kTensionReel + "        spool_mass_kg: -1\n"),
       {},
       "spool",
       "case.yaml:20:"},
      // A law's states (theory.md 5.3, T 78a-b).
      {"a negative sample period",
       withReel(replaceOnce(kRateReel, "pitch_rate_gain: 1.0}",
                            "pitch_rate_gain: 1.0, sample_period_s: -1}")),
       {},
       "sample period",
       "case.yaml:19:"},
      {"too many samples",
       withReel(replaceOnce(kRateReel, "pitch_rate_gain: 1.0}",
                            "pitch_rate_gain: 1.0, sample_period_s: 1.0e-6}")),
       {},
       "sampled",
       "case.yaml:"},
      // A motor (theory.md 5.9).
      {"a motor and a tension range",
       withReel(kTensionReel + "        motor: {spool_radius_m: 0.2}\n"),
       {},
       "torque and power",
       "case.yaml:17:"},
      {"a motor without a radius",
       withReel(kTensionReelNoLaw + "        motor: {max_torque_n_m: 2}\n"),
       {},
       "spool_radius_m",
       "case.yaml:17:"},
      {"a motor's negative inertia",
       withReel(kTensionReelNoLaw + "        motor: {spool_radius_m: 0.2, inertia_kgm2: -1}\n"),
       {},
       "[0, 1e18]",
       "case.yaml:17:"},
      {"a passive brake's motor",
       withReel(kTensionReelNoLaw +
                "        brake: passive\n        motor: {spool_radius_m: 0.2}\n"),
       {},
       "brake: active",
       "case.yaml:18:"},
      // Stick and slip (theory.md 5.6).
      {"a breakaway force below the Coulomb friction",
       withReel(kTensionReel + "        coulomb_n: 0.5\n        static_friction_n: 0.2\n"),
       {},
       "at least coulomb_n",
       "case.yaml:21:"},
      {"a negative breakaway force",
       withReel(kTensionReel + "        static_friction_n: -1\n"),
       {},
       "must not be negative",
       "case.yaml:20:"},
      {"a smoothing speed on a reel that sticks and slips",
       withReel(kTensionReel + "        brake: passive\n        coulomb_speed_m_s: 0.01\n"),
       {},
       "exact Coulomb friction",
       "case.yaml:21:"},
      {"a passive brake that pulls",
       withReel(replaceOnce(kTensionReel, "min_tension_n: 0.1", "min_tension_n: -0.1") +
                "        brake: passive\n"),
       {},
       "a passive brake only resists the motion",
       "case.yaml:17:"},
      {"an unknown brake",
       withReel(kTensionReel + "        brake: magnetic\n"),
       {},
       "expected active, passive or capstan, got 'magnetic'",
       "case.yaml:20:"},
      {"a one-way reel started reeling in",
       withReel(kRateReel + "        one_way: true\n        initial_rate_m_s: -1\n"),
       {},
       "only pays out",
       "case.yaml:21:"},
      // A stationary spool's capstan brake (theory.md 5.7).
      {"a capstan brake without its capstan keys",
       withReel(kTensionReelNoLaw + "        brake: capstan\n"),
       {},
       "needs its capstan: keys",
       "case.yaml:17:"},
      {"a capstan brake with a tension limit",
       withReel(kTensionReelNoLaw + kBrakeCapstan + kCapstan + "        max_tension_n: 5\n"),
       {},
       "sets the tension itself",
       "case.yaml:20:"},
      {"a capstan with negative wraps",
       withReel(kTensionReelNoLaw + kBrakeCapstan +
                replaceOnce(kCapstan, "wraps: 2",
                            "wraps: {profile: linear, from: 2, to: -1, "
                            "duration_s: 100}")),
       {},
       "never negative",
       "case.yaml:18:"},
      {"a capstan whose core is wider than its winding",
       withReel(kTensionReelNoLaw + kBrakeCapstan +
                replaceOnce(kCapstan, "core_radius_m: 0.05", "core_radius_m: 0.5")),
       {},
       "0 < core_radius_m < outer_radius_m",
       "case.yaml:19:"},
      {"a capstan with a rise table and radii",
       withReel(kTensionReelNoLaw + kBrakeCapstan +
                replaceOnce(kCapstan, "}\n", ", rise: {lengths_m: [0], factors: [1]}}\n")),
       {},
       "not both",
       "case.yaml:19:"},
      {"a capstan's key elsewhere",
       withReel(kTensionReel + kCapstan),
       {},
       "belongs to a reel with brake: capstan",
       "case.yaml:20:"},
      {"an end stop's damping without its stiffness",
       withReel(kTensionReel + "        end_damping_n_s_per_m: 10\n"),
       {},
       "needs its stiffness",
       "case.yaml:20:"},
      {"an elastic end stop on a reel that sticks and slips",
       withReel(kTensionReel + "        brake: passive\n        end_stiffness_n_per_m: 1000\n"),
       {},
       "takes no elastic end stop",
       "case.yaml:21:"},
      {"a one-way flag that is not one",
       withReel(kRateReel + "        one_way: 3\n"),
       {},
       "expected true or false",
       "case.yaml:20:"},
  };
  expectRefused(cases);
  EXPECT_EQ(errorOf(withReel(kTensionReel + "        brake: passive\n        static_friction_n: "
                                            "0.5\n        one_way: true\n")),
            "");
  EXPECT_EQ(errorOf(withReel(kTensionReelNoLaw + kBrakeCapstan + kCapstan)), "");
  EXPECT_EQ(errorOf(withReel(kRateReel)), "");
  EXPECT_EQ(errorOf(withReel(kTensionReel)), "");
}

// A controlled attachment's refusals (theory.md 5.4): on the good scenario's tether (line 14).
TEST(InputRefusal, OffsetControlIsRefusedWithItsLocation) {
  const std::string good =
      "    attachment:\n      offset_m: [1, 1, 1]\n      control:\n"
      "        stroke_m: [0, 10, 10]\n"
      "        law: {type: libration_pd, pitch_gain_m: 0, "
      "pitch_rate_gain_m: 200, roll_gain_m: 0, roll_rate_gain_m: 200}\n";
  auto with = [](const std::string& block) {
    return edit("    attachment: {offset_m: [1, 1, 1]}\n", block);
  };
  EXPECT_EQ(errorOf(with(good)), "");
  const std::vector<Case> cases = {
      {"law without a gain",
       with(replaceOnce(good, ", roll_rate_gain_m: 200", "")),
       {},
       "roll_rate_gain_m",
       "case.yaml:18:"},
      {"no stroke",
       with(replaceOnce(good, "        stroke_m: [0, 10, 10]\n", "")),
       {},
       "stroke_m",
       "case.yaml:17:"},
      {"negative stroke",
       with(replaceOnce(good, "[0, 10, 10]", "[0, -10, 10]")),
       {},
       "stroke",
       "case.yaml:17:"},
      {"unknown law",
       with(replaceOnce(good, "libration_pd", "lqr")),
       {},
       "unknown offset law",
       "case.yaml:18:"},
      {"zero servo",
       with(good),
       {"links.tether.attachment.control.servo_time_constant_s=0"},
       "servo time constant",
       "--set links.tether.attachment.control.servo_time_constant_s=0"},
      {"a moving nominal offset",
       with(replaceOnce(good, "      offset_m: [1, 1, 1]\n",
                        "      profile: sinusoidal\n      mean_m: [1, 1, 1]\n"
                        "      amplitude_m: [0.1, 0, 0]\n      frequency_hz: 0.001\n")),
       {},
       "constant offset_m",
       "case.yaml:15:"},
      {"below a tether",
       edit("    rigid: {mass_kg: 500, inertia_kgm2: [200, 400, 400]}\n",
            "    rigid: {mass_kg: 500, inertia_kgm2: [200, 400, 400]}\n    attachment:\n"
            "      control: {stroke_m: [1, 1, 1]}\n"),
       {},
       "rigid body",
       "case.yaml:"},
  };
  expectRefused(cases);
}

// A body's thrusters and attitude hold (theory.md 5.8), on the good scenario's tip body: its
// thruster on line 20, its hold on line 21.
TEST(InputRefusal, BodyActuatorsAreRefusedWithTheirLocation) {
  const std::string thruster =
      "        - {name: out, point_m: [0, 0, 0], direction: [1, 0, 0], thrust: 2.0}\n";
  const std::string hold =
      "      attitude_hold: {stiffness_n_m_per_rad: 5, damping_n_m_s_per_rad: 90}\n";
  auto with = [](const std::string& thrusters, const std::string& attitude) {
    return edit("    rigid: {mass_kg: 500, inertia_kgm2: [200, 400, 400]}\n",
                "    rigid:\n      mass_kg: 500\n      inertia_kgm2: [200, 400, 400]\n"
                "      thrusters:\n" +
                    thrusters + attitude);
  };
  EXPECT_EQ(errorOf(with(thruster, hold)), "");
  EXPECT_EQ(errorOf(with(thruster, hold), {"links.sub.rigid.attitude_hold.frame=inertial"}), "");
  const std::vector<Case> cases = {
      {"a zero direction",
       with(replaceOnce(thruster, "[1, 0, 0]", "[0, 0, 0]"), hold),
       {},
       "nonzero vector",
       "case.yaml:20:"},
      {"a negative thrust",
       with(replaceOnce(thruster, "thrust: 2.0", "thrust: -1.0"), hold),
       {},
       "[0, 1e7]",
       "case.yaml:20:"},
      {"a thruster named twice",
       with(thruster + thruster, hold),
       {},
       "used twice",
       "case.yaml:21:"},
      {"an unknown thruster key",
       with(replaceOnce(thruster, "point_m", "pont_m"), hold),
       {},
       "pont_m",
       "case.yaml:20:"},
      {"a thruster without a name",
       with(replaceOnce(thruster, "name: out, ", ""), hold),
       {},
       "name",
       "case.yaml:20:"},
      {"an unknown frame",
       with(thruster, replaceOnce(hold, "{", "{frame: body, ")),
       {},
       "orbital",
       "case.yaml:21:"},
      {"a negative damping",
       with(thruster, replaceOnce(hold, "damping_n_m_s_per_rad: 90", "damping_n_m_s_per_rad: -9")),
       {},
       "[0, 1e15]",
       "case.yaml:21:"},
      {"no stiffness",
       with(thruster, replaceOnce(hold, "stiffness_n_m_per_rad: 5, ", "")),
       {},
       "stiffness_n_m_per_rad",
       "case.yaml:21:"},
      {"a deadband of 180 deg",
       with(thruster, replaceOnce(hold, "}", ", deadband_deg: 180}")),
       {},
       "[0, 180)",
       "case.yaml:21:"},
  };
  expectRefused(cases);
}

// The environment section's refusals (docs/scenario.md, "environment"), inserted after the orbit
// (line 2, so the section starts on line 3).
TEST(InputRefusal, EnvironmentIsRefusedWithItsLocation) {
  const std::string orbit = "orbit: {altitude_km: 289, first_link: pinned}\n";
  auto with = [&](const std::string& block) { return edit(orbit, orbit + block); };
  const std::string good =
      "environment:\n  epoch: 2026-03-20T12:00:00Z\n  gravity: {model: zonal, degree: 4}\n";
  EXPECT_EQ(errorOf(with(good)), "");
  EXPECT_EQ(errorOf(with("environment:\n")), "");  // empty: the epoch's Earth, point mass
  const std::vector<Case> cases = {
      {"epoch that does not parse",
       with(replaceOnce(good, "2026-03-20T12:00:00Z", "20 March 2026")),
       {},
       "UTC date and time",
       "case.yaml:4:"},
      {"impossible date",
       with(replaceOnce(good, "2026-03-20", "2026-02-30")),
       {},
       "UTC date and time",
       "case.yaml:4:"},
      {"epoch without its zone",
       with(good),
       {"environment.epoch=2026-03-20T12:00:00"},
       "UTC date and time",
       "--set environment.epoch=2026-03-20T12:00:00"},
      {"drag without an atmosphere (it would be silently nothing)",
       with(good),
       {"links.tether.tether.drag={cd: 2.2, diameter_m: 0.002}"},
       "drag needs an atmosphere",
       "--set links.tether.tether.drag="},
      {"degree 5",
       with(replaceOnce(good, "degree: 4", "degree: 5")),
       {},
       "2, 3 or 4",
       "case.yaml:5:"},
      {"fractional degree",
       with(replaceOnce(good, "degree: 4", "degree: 2.5")),
       {},
       "whole number",
       "case.yaml:5:"},
      {"unknown gravity model",
       with(replaceOnce(good, "zonal", "egm2008")),
       {},
       "point_mass or zonal",
       "case.yaml:5:"},
      {"unknown key",
       with(good + "  atmosfere: {}\n"),
       {},
       "unknown key 'atmosfere'",
       "case.yaml:6:"},
      {"one node", with(good + "  tether_nodes: 1\n"), {}, "2 to 64", "case.yaml:6:"},
      {"exponential without its scale height",
       with(good + "  atmosphere: {model: exponential, density_kg_m3: 1e-11, altitude_km: 300}\n"),
       {},
       "scale_height_km",
       "case.yaml:6:"},
      {"negative density",
       with(good + "  atmosphere: {model: exponential, density_kg_m3: -1e-11, altitude_km: 300, "
                   "scale_height_km: 50}\n"),
       {},
       "reference density",
       "case.yaml:6:"},
      {"bulge of a model without one",
       with(good + "  atmosphere: {model: table, bulge_exponent: 4}\n"),
       {},
       "diurnal bulge",
       "case.yaml:6:"},
      {"bulge exponent 8",
       with(good + "  atmosphere: {model: harris_priester, bulge_exponent: 8}\n"),
       {},
       "[2, 6]",
       "case.yaml:6:"},
      {"unknown atmosphere",
       with(good + "  atmosphere: {model: msis}\n"),
       {},
       "nrlmsise00",
       "case.yaml:6:"},
      {"solar activity of a model without it",
       with(good + "  atmosphere: {model: harris_priester, f107: 100}\n"),
       {},
       "only the nrlmsise00 model",
       "case.yaml:6:"},
      {"Ap beyond its scale",
       with(good + "  atmosphere: {model: nrlmsise00, ap: 500}\n"),
       {},
       "between 0 and 400",
       "case.yaml:6:"},
      {"negative F10.7",
       with(good + "  atmosphere: {model: nrlmsise00, f107: -3}\n"),
       {},
       "F10.7",
       "case.yaml:6:"},
      {"negative area",
       edit("    rigid: {mass_kg: 500, inertia_kgm2: [200, 400, 400]}\n",
            "    rigid: {mass_kg: 500, inertia_kgm2: [200, 400, 400], drag: {cd: 2.2, area_m2: "
            "-1}}\n"),
       {},
       "must be in [0, 1e+06]",
       "case.yaml:16:83"},
      {"drag without its diameter",
       edit("      length: {profile: constant, length_m: 20000}\n",
            "      length: {profile: constant, length_m: 20000}\n      drag: {cd: 2.2}\n"),
       {},
       "diameter_m",
       "case.yaml:14:"},
      {"IGRF degree 14",
       with(good + "  magnetic_field: {model: igrf, degree: 14}\n"),
       {},
       "1 (the tilted dipole) to 13",
       "case.yaml:6:"},
      {"IGRF at an epoch it does not cover",
       with(replaceOnce(good, "2026-03-20", "2031-03-20") +
            "  magnetic_field: {model: igrf, degree: 13}\n"),
       {},
       "cover the epochs 1900.0 to 2030.0",
       "case.yaml:4:"},
      {"a degree of the axial dipole",
       with(good + "  magnetic_field: {model: axial_dipole, degree: 2}\n"),
       {},
       "only the igrf model has a degree",
       "case.yaml:6:"},
      {"a current without the field",
       edit("      length: {profile: constant, length_m: 20000}\n",
            "      length: {profile: constant, length_m: 20000}\n      current: 1.5\n"),
       {},
       "needs the geomagnetic field",
       "case.yaml:14:"},
      {"the ohmic law without its resistance",
       edit("      length: {profile: constant, length_m: 20000}\n",
            "      length: {profile: constant, length_m: 20000}\n      current: {law: ohmic}\n"),
       {},
       "resistance_ohm",
       "case.yaml:14:"},
      {"a negative resistance",
       replaceOnce(
           with("environment: {epoch: 2026-03-20T12:00:00Z, magnetic_field: {model: "
                "igrf}}\n"),
           "      length: {profile: constant, length_m: 20000}\n",
           "      length: {profile: constant, length_m: 20000}\n      current: {law: ohmic, "
           "resistance_ohm: -5}\n"),
       {},
       "resistance",
       "case.yaml:15:"},
      {"an unknown current law",
       edit("      length: {profile: constant, length_m: 20000}\n",
            "      length: {profile: constant, length_m: 20000}\n      current: {law: plasma}\n"),
       {},
       "constant, table, ohmic, oml",
       "case.yaml:14:"},
      {"a bare tether without an ionosphere",
       replaceOnce(with("environment: {epoch: 2026-03-20T12:00:00Z, magnetic_field: {model: "
                        "igrf}}\n"),
                   "      length: {profile: constant, length_m: 20000}\n",
                   "      length: {profile: constant, length_m: 20000}\n      current: {law: oml, "
                   "width_m: 0.02, thickness_m: 5.0e-5, conductivity_s_m: 3.5e7}\n"),
       {},
       "needs environment.ionosphere",
       "case.yaml:15:"},
      {"a conductor that is a wire and a tape",
       edit("      length: {profile: constant, length_m: 20000}\n",
            "      length: {profile: constant, length_m: 20000}\n      current: {law: oml, "
            "diameter_m: 0.001, width_m: 0.02, conductivity_s_m: 3.5e7}\n"),
       {},
       "a round wire (diameter_m) or a tape, not both",
       "case.yaml:14:"},
      {"a contactor at neither end",
       edit("      length: {profile: constant, length_m: 20000}\n",
            "      length: {profile: constant, length_m: 20000}\n      current: {law: oml, "
            "diameter_m: 0.001, conductivity_s_m: 3.5e7, contactor: {end: middle, "
            "voltage_drop_v: 20}}\n"),
       {},
       "expected root or tip, got 'middle'",
       "case.yaml:14:"},
      {"a night fraction above one",
       with("environment: {epoch: 2026-03-20T12:00:00Z, ionosphere: {model: chapman, "
            "peak_density_m3: 1.0e12, peak_altitude_km: 300, scale_height_km: 60, "
            "night_fraction: 1.5}}\n"),
       {},
       "must be in [0, 1]",
       "case.yaml:3:158"},
  };
  expectRefused(cases);
}

// A file whose top level is no mapping is refused at its first node's line and column (an empty
// one at 1:1), and says what it found.
TEST(InputRefusal, TopLevelThatIsNoMappingHasALocation) {
  EXPECT_EQ(errorOf("\n\n  - a\n  - b\n"),
            "case.yaml:3:3: a scenario file is a mapping with orbit, links and simulation, not a "
            "list");
  EXPECT_EQ(errorOf("# nothing but\n5\n"),
            "case.yaml:2:1: a scenario file is a mapping with orbit, links and simulation, not a "
            "single value");
  EXPECT_EQ(errorOf(""),
            "case.yaml:1:1: a scenario file is a mapping with orbit, links and simulation, not an "
            "empty document");
}

TEST(InputRefusal, TheGoodScenarioAndItsLimitsAreAccepted) {
  EXPECT_EQ(errorOf(kGood), "");
  // Document markers that belong to the one document.
  EXPECT_EQ(errorOf("# a comment\n---\n" + kGood + "...\n# the end\n"), "");
  EXPECT_NE(errorOf(kGood + "...\nname: u\n").find("case.yaml:21:1"), std::string::npos);
  EXPECT_EQ(errorOf(edit("longitudinal: 1,", "longitudinal: 3,")), "");
  EXPECT_EQ(errorOf(kGood, {"simulation.output_interval_s=1e-5"}), "");  // 1e7 rows: the limit
  EXPECT_EQ(errorOf(kGood, {"orbit.mu_m3_s2=1.32712440018e20"}), "") << "the Sun";
}

}  // namespace
}  // namespace tethys
