// The state-derivative pipeline (order N), in named stages:
//   computePositions -> computeVelocities -> computeLinkTerms -> solveChain
// Each stage reads the Model (const) and the stages before it in the Workspace, and writes its
// own cache. Nothing here allocates after the Workspace is constructed.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string_view>
#include <vector>

#include "tethys/limits.hpp"
#include "tethys/loads.hpp"
#include "tethys/model.hpp"

namespace tethys {

class Workspace;
/// Called inside every state-derivative evaluation after positions and velocities are known
/// (read them with Workspace::link); writes loads. Must not allocate if the hot path is to stay
/// allocation free.
using LoadFunction =
    std::function<void(double t, const Model&, const Workspace&, std::vector<LinkLoads>&)>;

/// A read-only view of one link after an evaluation (Workspace::link): what load functions and
/// callers read. Frames: P is the simulation frame; "body" is the link's frame (docs/theory.md 1).
struct LinkView {
  const LinkModel* model = nullptr;  // the link's compiled description (name, kind, ...)
  Mat3 attitude = Mat3::Identity();  // body -> P
  Vec3 origin = Vec3::Zero();        // [m] D, the frame origin (the joint at its root), P
  Vec3 origin_rel = Vec3::Zero();    // [m] D less the reference orbit's position (full precision)
  Vec3 velocity = Vec3::Zero();      // [m/s] dD/dt, P
  Vec3 velocity_rel = Vec3::Zero();  // [m/s] dD/dt less the reference orbit's velocity
  Vec3 angular_velocity_B = Vec3::Zero();  // [rad/s] body axes
  double mass = 0.0;                       // [kg] at t (a deployer loses the tether it pays out)
  // A tether (zero or empty for a rigid body):
  double length = 0.0, length_rate = 0.0, length_accel = 0.0;  // [m], [m/s], [m/s^2]
  double reel_command = 0.0;        // [m/s] a reel under rate control: ldot_cmd after its limits
  double reel_force_command = 0.0;  // [N] a reel under tension control: its force, clipped
  Vec3 offset_command_B = Vec3::Zero();  // [m] a controlled attachment: d_cmd within its stroke
  /// A tether with a current in a magnetic field (theory.md 11.5), from its positions and
  /// velocities (known to a control law): the motional EMF root to tip (T 45) and the mean field
  /// along it, (1/l) int B dx.
  double emf = 0.0;                      // [V]
  Vec3 magnetic_field_P = Vec3::Zero();  // [T] P axes
  /// Modal coordinates delta [m] and their rates [m/s], in ModalIntegrals::modeX/Y/Z order.
  Eigen::Map<const VecX> modal{nullptr, 0}, modal_rate{nullptr, 0};
  /// EA eps(xi) [N]: the axial force of the assumed modes at x = xi l (eq. 18), xi in [0, 1].
  double strainTensionAt(double xi) const;
};

/// The in-plane (pitch) and out-of-plane (roll) angles of a link's x axis (a tether's
/// straight line from root to tip) in the local orbital frame of the reference orbit, and their
/// rates: what libration control laws feed back. Pitch is positive towards the direction of
/// motion, roll positive towards -z (the 3-2-1 angles of the outputs).
struct Libration {
  double pitch = 0.0, pitch_rate = 0.0;  // [rad], [rad/s]
  double roll = 0.0, roll_rate = 0.0;    // [rad], [rad/s]
};
Libration libration(const LinkView& link, const OrbitState& reference_orbit);
/// The same angles of the line from a point `from` to a point `to` (positions [m] and
/// velocities [m/s] in P): e.g. a tether's tip seen from its nominal attachment point.
Libration libration(const Vec3& from, const Vec3& from_velocity, const Vec3& to,
                    const Vec3& to_velocity, const OrbitState& reference_orbit);

/// Commands to the controlled actuators of one link, written by a ControlFunction.
struct ActuatorCommand {
  double reel_rate = 0.0;   // [m/s] ldot_cmd of a tether whose reel is under rate control
  double reel_force = 0.0;  // [N] the brake force of a reel under tension control (T 23)
  /// [-] the wraps n_w of a capstan brake (theory.md 5.7): its schedule's value before the call
  double reel_wraps = 0.0;
  /// [m] d_cmd of a link whose attachment is controlled (theory.md 5.4), its parent's body axes
  Vec3 offset_B = Vec3::Zero();
  /// [A] the current of a tether under CurrentLaw::kProfile (theory.md 11.5): its profile's
  /// value before the call
  double current = 0.0;
  /// [N] the thrust of each of a body's thrusters, in the order of RigidSpec::thrusters
  /// (theory.md 5.8): their schedules' values before the call
  std::array<double, limits::kMaxThrusters> thrust{};
  /// [rad] the target of a body's attitude hold, its 3-2-1 angles (pitch, roll, yaw) in the
  /// hold's frame (theory.md 5.8): the hold's own target before the call
  Vec3 attitude = Vec3::Zero();
};

/// A control law: called in every evaluation after positions and velocities are known (read
/// them with Workspace::link), before any link's terms; writes the commands, one per link. Before
/// the call each reel's command is its built-in law's (ReelLawSpec), or without one: a rate
/// reel's present rate (it keeps its rate, lddot = 0), a tension reel's 0 N (free pay-out).
/// Must not allocate if the hot path is to stay allocation free.
using ControlFunction =
    std::function<void(double t, const Model&, const Workspace&, std::vector<ActuatorCommand>&)>;

namespace detail {
struct WorkspaceData;  // the pipeline's caches (private to the library: src/chain/workspace.hpp)
}

/// Everything an evaluation writes: one per thread, for one model (which must outlive it).
/// Nothing is allocated after construction. What a caller reads of it: the links' views, the
/// time and the reference orbit of the last evaluation; its caches are the library's own.
class Workspace {
 public:
  /// loads: the user's load function; control: the control law of the model's controlled
  /// actuators. Both are called in every evaluation (both optional).
  explicit Workspace(const Model& model, LoadFunction loads = {}, ControlFunction control = {});
  ~Workspace();
  Workspace(Workspace&&) noexcept;
  Workspace& operator=(Workspace&&) noexcept;

  /// Link k, or the link of that name (std::out_of_range if there is none), as of the last
  /// evaluation (positions and velocities are there once computePositions/Velocities ran).
  LinkView link(int k) const;
  LinkView link(std::string_view name) const;
  double time() const;  // [s] of the last evaluation
  /// At time(): the orbit of the pinned first link's root, or the free chain's reference orbit.
  const OrbitState& referenceOrbit() const;
  const Model& model() const;  // the model it was made for

  /// The caller's hooks, called by every evaluation (empty if not given).
  const LoadFunction& loadFunction() const { return load_function_; }
  const ControlFunction& controlFunction() const { return control_function_; }

  /// The caches of the pipeline (a type private to the library).
  detail::WorkspaceData& data() { return *data_; }
  const detail::WorkspaceData& data() const { return *data_; }

 private:
  std::unique_ptr<detail::WorkspaceData> data_;
  LoadFunction load_function_;
  ControlFunction control_function_;
};

/// `side` picks the one-sided limit of the prescribed lengths and offsets where t is one of
/// their breakpoints (Model::breakpoints()); elsewhere it changes nothing.
void computePositions(const Model& model, Workspace& ws, double t, const double* y,
                      ProfileSide side = ProfileSide::kAfter);
void computeVelocities(const Model& model, Workspace& ws, const double* y);
void computeLinkTerms(const Model& model, Workspace& ws);
void solveChain(const Model& model, Workspace& ws);

/// The whole pipeline: y -> ydot (side as for computePositions). Returns false if the state is
/// not finite. ws must have been made for this Model (Workspace(model)): std::invalid_argument
/// otherwise (here and in computePositions, which every evaluation starts with).
bool evaluateDerivative(const Model& model, Workspace& ws, double t, const double* y, double* ydot,
                        ProfileSide side = ProfileSide::kAfter);

}  // namespace tethys
