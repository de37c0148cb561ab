// The compiled model: immutable, validated, SI units, modal integrals precomputed. One Model
// can serve many workspaces (threads, sweeps). Built from a SystemSpec by compile().
#pragma once

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "tethys/events.hpp"
#include "tethys/modal_integrals.hpp"
#include "tethys/orbit.hpp"
#include "tethys/profile.hpp"
#include "tethys/spec.hpp"
#include "tethys/state_layout.hpp"
#include "tethys/types.hpp"

namespace tethys {

struct RigidModel {
  double mass = 0.0;      // [kg] at t = 0
  Vec3 first_moment_B;    // [kg m] S = m c about the frame origin, body axes, t = 0
  Mat3 inertia_origin_B;  // [kg m^2] about the frame origin, body axes, t = 0
  // The rigid body that holds the deployer of the next tether carries the stowed tether as a
  // point mass at the attachment point (docs/theory.md section 5): m(t) = m(0) - rho (l(t) - l(0)).
  int deploys_tether = -1;              // index of the tether it deploys, or -1
  Vec3 stow_point_B = Vec3::Zero();     // [m] where the stowed tether sits (attachment at t = 0)
  double drag_area_cd = 0.0;            // [m^2] Cd A (theory.md 11.4)
  std::vector<ThrusterSpec> thrusters;  // its thrusters (theory.md 5.8)
  AttitudeHoldSpec attitude_hold;       // its attitude hold (theory.md 5.8)
  bool actuated() const { return !thrusters.empty() || attitude_hold.enabled; }
  /// How many of its thrusters are on/off (T 80a): each one's pulse end is a state.
  int pulsedThrusters() const {
    return static_cast<int>(std::count_if(thrusters.begin(), thrusters.end(),
                                          [](const ThrusterSpec& t) { return t.pulsed(); }));
  }
};

struct TetherModel {
  double ea = 0.0;       // [N]
  double density = 0.0;  // [kg/m]
  double damping = 0.0;  // [-] eta_d
  bool tension_only = false;
  Profile length = Profile::constant(1.0);  // [m]
  /// [m] l(0): the length at which a deployer above holds its spec mass (T 16). A cut within
  /// the tether takes away (1 - at_xi) l of it (theory.md 7.4).
  double length0 = 0.0;
  ReelSpec reel;  // a controlled reel: l, ldot are states (theory.md 5.1, 5.2)
  bool rateControlled() const { return reel.mode == ReelMode::kRate; }
  bool tensionControlled() const { return reel.mode == ReelMode::kTension; }
  bool controlledReel() const { return reel.mode != ReelMode::kPrescribed; }
  /// A reel whose built-in law is sampled: its held command is a state (T 78b).
  bool sampledLaw() const {
    return controlledReel() && reel.law.kind != ReelLawKind::kNone && reel.law.sample_period > 0.0;
  }
  /// A reel whose actuator lags its command: the command it applies is a state (T 78c).
  bool lagsCommand() const { return controlledReel() && reel.actuator_lag > 0.0; }
  /// A reel whose tracking law integrates its error: chi is a state (T 78a).
  bool integratesError() const {
    return controlledReel() && reel.law.kind == ReelLawKind::kTracking &&
           reel.law.tracking.integral_gain != 0.0;
  }
  /// A controlled reel locked by an event (theory.md 7.3): its length holds (lddot = 0, and ldot
  /// is 0 from the lock on) whatever its servo or brake commands.
  bool reel_locked = false;
  /// A latching tension reel held by its static friction (theory.md 5.6): its length holds as a
  /// locked one's until the force that holds it exceeds what it can hold.
  bool reel_stuck = false;
  /// A switched libration limit that has cut the current off (T 83a): on again when the
  /// libration falls below its A_on.
  bool current_off = false;
  /// A latching reel that slips: the way it moves (+1 paying out, -1 reeling in), against which
  /// its Coulomb friction (and a passive brake) acts (T 76).
  int slip_direction = 1;
  /// A latching reel's state at the rate ldot [m/s] (theory.md 5.6): stuck at rest, else
  /// slipping its rate's way.
  void latchAt(double ldot) {
    reel_stuck = reel.latches() && ldot == 0.0;
    slip_direction = ldot < 0.0 ? -1 : 1;
  }
  /// The reel holds the tether's length: locked, or stuck.
  bool holdsLength() const { return reel_locked || reel_stuck; }
  /// A tension reel whose lddot comes from its l equation (T 15, T 23): it holds no length.
  bool solvesLength() const { return tensionControlled() && !holdsLength(); }
  double law_mass = 0.0;  // [kg] the tension laws' reference mass (T 24, T 78), resolved
  double tip_mass = 0.0;  // [kg] mass of the body at the tip (0 for a free end); sets omega_i
  double drag_diameter_cd = 0.0;  // [m] Cd d (theory.md 11.4)
  TetherCurrentSpec current;      // its current (theory.md 11.5)
  int beads = 0;                  // a bead tether's number of point masses (theory.md 15)
  bool carriesCurrent() const { return current.law != CurrentLaw::kNone; }
  /// Modal integrals, shared by every tether of the model with the same mode counts (they depend
  /// on nothing else), so that a long chain reads one copy.
  std::shared_ptr<const ModalIntegrals> modal_integrals;
  const ModalIntegrals& modal() const { return *modal_integrals; }
};

struct LinkModel {
  std::string name;
  LinkKind kind = LinkKind::kRigid;
  /// The link it hangs from (the one before it), or -1 for a root: the first link, or a link an
  /// event freed (a released body, a tether cut at its root, the piece of a tether cut within
  /// it: theory.md 7.4), which flies on free with what hangs below it. The links of one part are
  /// contiguous: a root and the links after it up to the next.
  int parent = -1;
  RigidModel rigid;
  TetherModel tether;
  VectorProfile attachment;          // [m] origin of this link in the parent's frame (eq. 26 d_i)
  OffsetControlSpec offset_control;  // the attachment under control: d, ddot are states (5.4)
  bool controlledOffset() const { return offset_control.enabled; }
  LinkInitial initial;                  // initial conditions relative to the local orbital frame
  LinkLayout layout;                    // where its coordinates sit in the state (state_layout.hpp)
  int nv() const { return layout.nv; }  // link velocity size, Ddot included
  /// The link's role: a tether (a length, a reel, end tensions) or a rigid body. What depends
  /// on how a kind is modelled (its coordinates, its terms) goes through the library's kind
  /// parts instead (docs/architecture.md).
  bool isTether() const { return kind != LinkKind::kRigid; }
  /// A tether of point masses (docs/theory.md 15) rather than of assumed modes.
  bool isBeads() const { return kind == LinkKind::kBeads; }
  /// "tether" or "rigid": the kind's name in files, the command line and Python.
  const char* kindName() const { return isTether() ? "tether" : "rigid"; }
  /// [kg] Its own mass at t = 0: a body's (a deployer's with its stowed tether), a tether's
  /// rho l(0).
  double initialMass() const { return isTether() ? tether.density * tether.length0 : rigid.mass; }
  /// A tether whose reel is under rate or tension control (l, ldot are states; theory.md 5.1-5.2).
  bool controlledReel() const { return isTether() && tether.controlledReel(); }
  /// A tether whose current is a profile, which a control law may replace (theory.md 11.5).
  bool commandableCurrent() const {
    return isTether() && tether.current.law == CurrentLaw::kProfile;
  }
  /// A tether whose current its libration cuts back (theory.md 11.5, T 83).
  bool librationLimitedCurrent() const {
    return isTether() && tether.carriesCurrent() && tether.current.libration_limit.enabled;
  }
  /// One whose limit switches it off and on (T 83a: the run's events current_off, current_on).
  bool switchedCurrent() const {
    return librationLimitedCurrent() && tether.current.libration_limit.switched;
  }
  /// A body with thrusters or an attitude hold (theory.md 5.8).
  bool actuatedBody() const { return !isTether() && rigid.actuated(); }
  /// Something a control law commands (ActuatorCommand): a controlled reel or attachment, a
  /// current given as a profile, or a body's thrusters and attitude hold.
  bool commandable() const {
    return controlledReel() || controlledOffset() || commandableCurrent() || actuatedBody();
  }
  /// The environment exerts on it more than gravity: drag (it declares drag, and there is an
  /// atmosphere) or the Lorentz force (a tether with a current, and a magnetic field).
  bool feelsDragOrLorentz(const EnvironmentModel& env) const {
    const bool drag = isTether() ? tether.drag_diameter_cd > 0.0 : rigid.drag_area_cd > 0.0;
    return (drag && env.hasAtmosphere()) || feelsLorentz(env);
  }
  /// A tether with a current in a magnetic field (theory.md 11.5): it has an EMF and a field.
  bool feelsLorentz(const EnvironmentModel& env) const {
    return isTether() && tether.carriesCurrent() && env.enabled && env.hasMagneticField();
  }
};

struct Model {
  std::string name;
  /// What it was compiled from (a `set` action compiles a changed copy: theory.md 7.3).
  std::shared_ptr<const SystemSpec> spec;
  std::vector<LinkModel> links;
  /// The releases and cuts applied to it, in order (theory.md 7.4): a `set` compiles the spec
  /// again and applies them again.
  std::vector<AppliedAction> separations;
  FirstLinkMode first_link = FirstLinkMode::kPinned;
  KeplerOrbit orbit;  // reference orbit in the simulation frame P (pinned link 0, or the CM)
  Mat3 eci_from_P;    // rotation from the simulation frame P to the Earth-centred inertial frame
  EnvironmentModel environment;  // the Earth's orientation and fields (theory.md 11)
  int npos = 0, nvel = 0;        // positions and velocities in the state (velocities start at npos)
  int nact = 0;                  // actuator states after them (controlled reels: l, ldot)
  PinnedOrbitLayout pinned_orbit;  // a perturbed pinned first link's orbit (theory.md 11.7)
  ReferenceLayout reference;       // the re-based reference orbit (theory.md 11.6)
  /// The roots of the parts events made (k > 0), each with its own reference orbit after the
  /// model's (LinkLayout::part_reference, theory.md 7.4), and the size of their blocks.
  std::vector<int> separated_roots;
  int npart_references = 0;
  int ncharts = 0;  // the tethers' charts, last (3 each; theory.md 3.6)
  int stateSize() const {
    return npos + nvel + nact + pinned_orbit.size() + reference.size() + npart_references + ncharts;
  }
  /// Where the state's constant blocks (the reference orbits', the charts) start: they are its
  /// last entries, constant between the run's restarts.
  int constantBlocksStart() const {
    return stateSize() - reference.size() - npart_references - ncharts;
  }
  int numLinks() const { return static_cast<int>(links.size()); }
  /// The index of the link named `name`, or -1.
  int linkIndex(const std::string& link_name) const {
    for (int k = 0; k < numLinks(); ++k)
      if (links[k].name == link_name) return k;
    return -1;
  }
  /// Link k carries the next link (which hangs from it); false at a chain's end or at a part's.
  bool hasChild(int k) const { return links[k].layout.has_child; }
  /// A joint at link k's root (eq. 26): every link that hangs from another, and a pinned first
  /// link (its joint prescribes its root's motion). A free root has none: its root is a state.
  bool hasJoint(int k) const { return !links[k].layout.hasRootState(); }
  /// The link that ends the part link k is in (one past its last link).
  int partEnd(int k) const {
    int e = k + 1;
    while (e < numLinks() && links[e].parent >= 0) ++e;
    return e;
  }
  /// The root of the part link k is in (the link it hangs from, and so on, up to a root).
  int partRoot(int k) const {
    while (links[k].parent >= 0) k = links[k].parent;
    return k;
  }
  bool pinned() const { return first_link == FirstLinkMode::kPinned; }
  /// Breakpoints of all prescribed profiles (the integrator stops at each).
  std::vector<double> breakpoints() const;
};

/// Validates the spec and compiles it. Throws tethys::SpecError with the link name and key.
Model compile(const SystemSpec& spec);
/// The state at t = 0 from the links' initial conditions (relative to the local orbital frame
/// of the reference orbit at t = 0), with longitudinal modes at static equilibrium where asked.
VecX initialState(const Model& model);

class Workspace;
/// Inverse dynamics with all free accelerations zero: the generalized forces (one per free
/// velocity, state order) that would hold every coordinate in its present motion. O(N).
void holdingForces(const Model& model, Workspace& ws, double t, const double* y, VecX& holding);

}  // namespace tethys
