// The geometry of a run at an output time (docs/scenario.md, "Geometry"): where every body is and
// how it is turned, the shape of every tether at points along it (from its modal coordinates),
// the tension there and the orbit, for the 3-D view (`tethys view`) and for any user who wants
// positions rather than angles. One record is a flat array of doubles whose fields are listed,
// with their shapes, by GeometryLayout: the one place that knows the record's layout.
#pragma once

#include <string>
#include <vector>

#include "tethys/dynamics.hpp"
#include "tethys/outputs.hpp"

namespace tethys {

/// One field of a geometry record: `count` doubles from `offset`, row-major with `shape`
/// (shape {} is a scalar; {bodies, 3} a position per body).
struct GeometryField {
  std::string name, unit, meaning;
  std::vector<int> shape;
  int offset = 0;
  int count() const;
};

/// A rigid body's display box: the uniform box with the body's mass and principal moments about
/// its centre of mass at t = 0 (docs/theory.md T 57), and the rotation from the box's axes (its
/// principal axes) to the body's.
struct BodyBox {
  Vec3 size_m = Vec3::Zero();             // [m] edge lengths along the principal axes
  Quat body_from_box = Quat::Identity();  // principal axes -> body axes
  Vec3 center_of_mass_B = Vec3::Zero();   // [m] in the body frame
};
BodyBox bodyBox(const RigidModel& body);

/// The record's layout for a model, with `tether_points` points along each tether at
/// xi = i / (tether_points - 1) (2 to 65). With events, the links the run may come to have (a cut
/// within a tether adds its piece, theory.md 7.4), NaN in the records before they exist.
class GeometryLayout {
 public:
  GeometryLayout(const Model& model, int tether_points, const std::vector<EventSpec>& events = {});
  /// The record's size of a chain of `bodies` bodies and `tethers` tethers (what a scenario's
  /// geometry file will take, before there is a model).
  static long recordSize(long bodies, long tethers, int tether_points);
  const std::vector<GeometryField>& fields() const { return fields_; }
  const GeometryField& field(const std::string& name) const;  // std::out_of_range if absent
  int recordSize() const { return record_size_; }
  int tetherPoints() const { return static_cast<int>(xi_.size()); }
  const std::vector<double>& xi() const { return xi_; }
  /// The links the records hold: the model's, and the pieces its events' cuts may add.
  const std::vector<LinkModel>& links() const { return links_; }
  const std::vector<int>& bodies() const { return bodies_; }    // indices in links() of bodies
  const std::vector<int>& tethers() const { return tethers_; }  // indices in links() of tethers

  /// One record (recordSize() doubles) of the state that `ws` was last evaluated at, at time t:
  /// evaluateDerivative (or OutputTable::row) must have run on it. `state` is that state's
  /// OutputState (OutputTable::row gives it), or computed here (its pitches then the principal
  /// values).
  void record(const Model& model, const Workspace& ws, double t, double* out,
              const OutputState* state = nullptr) const;

 private:
  GeometryLayout(int bodies, int tethers, int tether_points);  // fields_ and xi_ alone
  GeometryLayout(int tether_points, std::vector<LinkModel> links);
  int add(std::string name, std::string unit, std::vector<int> shape, std::string meaning);
  std::vector<GeometryField> fields_;
  std::vector<double> xi_;
  std::vector<LinkModel> links_;
  std::vector<std::string> names_;  // links_'s
  std::vector<int> bodies_, tethers_;
  int record_size_ = 0;
  // Offsets of the fields, in the order record() fills them.
  int time_, cm_r_, cm_v_, frame_q_, body_r_, body_r_eci_, body_q_, body_q_eci_, points_, tension_,
      slack_, length_, angles_;
};

}  // namespace tethys
