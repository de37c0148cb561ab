// tethys._core.simulate: one run of a compiled model with its scenario's simulation settings,
// optionally written to a directory exactly as `tethys run` writes it (the same RunWriter and
// summary), with the user's Python load function and control law as callbacks. The run holds
// no GIL except inside a callback and for a signal check every 50 ms of wall time, so Ctrl-C
// ends it at the next step and raises KeyboardInterrupt.
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>

#include "bindings.hpp"
#include "run/geometry_file.hpp"
#include "run/run_recorder.hpp"
#include "run/run_state.hpp"
#include "tethys/simulate.hpp"

namespace tethys::python {

namespace {

Vec3 vec3(const py::handle& v, const std::string& what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(v);
  if (!a || a.ndim() != 1 || a.shape(0) != 3) throw py::value_error(what + ": expected 3 numbers");
  return Vec3(a.data()[0], a.data()[1], a.data()[2]);
}

py::array_t<double> array(const double* p, std::vector<py::ssize_t> shape) {
  py::array_t<double> a(shape);
  std::memcpy(a.mutable_data(), p, sizeof(double) * a.size());
  return a;
}

// What a callback sees of the chain after an evaluation: one dict per link (P axes; body axes
// where the key says _B), with a tether's pitch and roll in the reference orbit's frame.
py::list linkStates(const Model& model, const Workspace& ws) {
  py::list out;
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkView v = ws.link(k);
    py::dict d;
    d["name"] = v.model->name;
    d["kind"] = v.model->kindName();
    d["mass_kg"] = v.mass;
    // (Eigen is column-major: the transpose's storage is the matrix's rows)
    const Mat3 rows = v.attitude.transpose();
    d["attitude"] = array(rows.data(), {3, 3});
    d["origin_m"] = array(v.origin.data(), {3});
    d["origin_rel_m"] = array(v.origin_rel.data(), {3});
    d["velocity_m_s"] = array(v.velocity.data(), {3});
    d["velocity_rel_m_s"] = array(v.velocity_rel.data(), {3});
    d["angular_velocity_B_rad_s"] = array(v.angular_velocity_B.data(), {3});
    if (v.model->isTether()) {
      d["length_m"] = v.length;
      d["length_rate_m_s"] = v.length_rate;
      const Libration lib = libration(v, ws.referenceOrbit());
      d["pitch_rad"] = lib.pitch;
      d["pitch_rate_rad_s"] = lib.pitch_rate;
      d["roll_rad"] = lib.roll;
      d["roll_rate_rad_s"] = lib.roll_rate;
      if (v.model->feelsLorentz(model.environment)) {  // (theory.md 11.5)
        d["emf_v"] = v.emf;
        d["magnetic_field_t"] = array(v.magnetic_field_P.data(), {3});
      }
    }
    out.append(d);
  }
  return out;
}

int linkIndex(const Model& model, const std::string& name, const char* what) {
  const int k = model.linkIndex(name);
  if (k < 0) throw py::key_error(std::string(what) + ": no link named '" + name + "'");
  return k;
}

// The callbacks' shared state: the first Python error raised in one (the run then stops at the
// next step and the error is raised by simulate), and the signal check's clock.
struct CallbackState {
  std::optional<py::error_already_set> error;
  std::string raised_in;  // "loads", "control" or "" (the signal check)
  std::chrono::steady_clock::time_point last_check = std::chrono::steady_clock::now();
  bool failed() const { return error.has_value(); }
};

// Calls the user's fn(t, links) and hands each {link: {field: value}} entry of what it returns
// to set(k, field, value, where); a Python error (raised by fn or by set) is kept in state.
// Returns false if the call failed.
template <class Set>
bool callPython(const py::object& fn, double t, const Model& model, const Workspace& ws,
                const char* what, CallbackState& state, Set set) {
  try {
    const py::object r = fn(t, linkStates(model, ws));
    if (r.is_none()) return true;
    for (const auto& [key, value] : py::cast<py::dict>(r)) {
      const std::string name = py::cast<std::string>(key);
      const int k = linkIndex(model, name, what);
      for (const auto& [field, v] : py::cast<py::dict>(value)) {
        const std::string f = py::cast<std::string>(field);
        set(k, f, v, std::string(what) + "['" + name + "']['" + f + "']");
      }
    }
    return true;
  } catch (py::error_already_set& e) {
    state.error = std::move(e);
  } catch (const py::builtin_exception& e) {  // (KeyError, ValueError, ... raised here)
    e.set_error();
    state.error = py::error_already_set();
  } catch (const std::exception& e) {
    PyErr_SetString(PyExc_RuntimeError, e.what());
    state.error = py::error_already_set();
  }
  state.raised_in = what;
  return false;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Refuses (ValueError) a command for an actuator the link does not have: it would be dropped.
void requireActuator(bool has_actuator, const std::string& where, const char* actuator) {
  if (!has_actuator) throw py::value_error(where + ": the link has no " + actuator + " to command");
}

LoadFunction pythonLoads(const py::object& fn, CallbackState& state) {
  if (fn.is_none()) return {};
  return [fn, &state](double t, const Model& model, const Workspace& ws,
                      std::vector<LinkLoads>& loads) {
    py::gil_scoped_acquire gil;
    const bool ok =
        !state.failed() &&
        callPython(fn, t, model, ws, "loads", state,
                   [&](int k, const std::string& f, const py::handle& v, const std::string& where) {
                     LinkLoads& l = loads[k];
                     if (f == "force_n")
                       l.force = vec3(v, where);
                     else if (f == "point_B_m" && model.links[k].isTether())
                       throw py::value_error(where +
                                             ": a tether's force acts at its tip (point_B_m is "
                                             "a rigid body's point; see distributed_n_m)");
                     else if (f == "point_B_m")
                       l.point_B = vec3(v, where);
                     else if (f == "torque_B_nm" && model.links[k].isTether())
                       throw py::value_error(where +
                                             ": a tether takes no torque (a rigid "
                                             "body's load)");
                     else if (f == "torque_B_nm")
                       l.torque_B = vec3(v, where);
                     else if (f == "distributed_n_m" && !model.links[k].isTether())
                       throw py::value_error(where + ": a load per unit length is a tether's");
                     else if (f == "distributed_n_m")
                       l.distributed = vec3(v, where);
                     else
                       throw py::key_error(where +
                                           ": unknown (force_n, point_B_m, "
                                           "torque_B_nm, distributed_n_m)");
                   });
    if (!ok) loads[0].force = Vec3::Constant(kNaN);  // (the run stops at the next step)
  };
}

// A body's thrust commands, {thruster name: N} (theory.md 5.8): names it does not have refused.
void thrustCommands(const LinkModel& lm, const py::handle& v, const std::string& where,
                    ActuatorCommand& c) {
  requireActuator(!lm.isTether() && !lm.rigid.thrusters.empty(), where, "thruster");
  if (!py::isinstance<py::dict>(v))
    throw py::type_error(where + ": expected {thruster name: thrust [N]}");
  const auto& ths = lm.rigid.thrusters;
  for (const auto& [name, value] : py::reinterpret_borrow<py::dict>(v)) {
    const std::string n = py::str(name);
    const auto it =
        std::find_if(ths.begin(), ths.end(), [&](const auto& th) { return th.name == n; });
    if (it == ths.end()) throw py::key_error(where + ": the body has no thruster '" + n + "'");
    c.thrust[it - ths.begin()] = value.cast<double>();
  }
}

ControlFunction pythonControl(const py::object& fn, CallbackState& state) {
  if (fn.is_none()) return {};
  return [fn, &state](double t, const Model& model, const Workspace& ws,
                      std::vector<ActuatorCommand>& commands) {
    py::gil_scoped_acquire gil;
    const bool ok =
        !state.failed() &&
        callPython(
            fn, t, model, ws, "control", state,
            [&](int k, const std::string& f, const py::handle& v, const std::string& where) {
              ActuatorCommand& c = commands[k];
              const LinkModel& lm = model.links[k];
              const bool tether = lm.isTether();
              if (f == "reel_rate_m_s") {
                requireActuator(tether && lm.tether.rateControlled(), where,
                                "reel under rate control");
                c.reel_rate = v.cast<double>();
              } else if (f == "reel_force_n") {
                requireActuator(tether && lm.tether.tensionControlled() &&
                                    lm.tether.reel.brake != ReelBrake::kCapstan,
                                where, "reel under tension control (not a capstan)");
                c.reel_force = v.cast<double>();
              } else if (f == "reel_wraps") {
                requireActuator(tether && lm.tether.reel.brake == ReelBrake::kCapstan &&
                                    lm.tether.tensionControlled(),
                                where, "capstan brake");
                c.reel_wraps = v.cast<double>();
              } else if (f == "offset_B_m") {
                requireActuator(lm.controlledOffset(), where, "controlled attachment");
                c.offset_B = vec3(v, where);
              } else if (f == "current_a") {
                requireActuator(lm.commandableCurrent(), where, "current given as a profile");
                c.current = v.cast<double>();
              } else if (f == "thrust_n") {  // (theory.md 5.8)
                thrustCommands(lm, v, where, c);
              } else if (f == "attitude_deg") {  // (pitch, roll, yaw) in the hold's frame
                requireActuator(!tether && lm.rigid.attitude_hold.enabled, where, "attitude hold");
                c.attitude = vec3(v, where) * kDegToRad;
              } else {
                throw py::key_error(where +
                                    ": unknown (reel_rate_m_s, reel_force_n, "
                                    "reel_wraps, offset_B_m, current_a, thrust_n, "
                                    "attitude_deg)");
              }
            });
    if (!ok)  // (a command that is not finite stops the run: theory.md 5)
      for (ActuatorCommand& c : commands) c.reel_rate = kNaN;
  };
}

py::dict simulateModel(std::shared_ptr<CompiledModel> cm, const py::object& out_dir,
                       const py::object& loads, const py::object& control,
                       const std::string& scenario_label, double time_limit_s,
                       const py::object& initial_state) {
  const Model& model = cm->model;
  const SimulationSpec& sim = cm->scenario.spec.simulation;
  // A continuation (theory.md 7.2): the saved run's state.json text, checked against the model.
  std::optional<SavedRun> saved;
  if (!cm->scenario.initial_state_file.empty() && !initial_state.is_none())
    throw py::value_error(
        "simulate: initial_state continues a saved run; the scenario's initial.state_file "
        "starts a new phase: give one of them");
  if (!initial_state.is_none()) {
    try {
      saved = parseStateJson(initial_state.cast<std::string>(), "initial_state", model, sim);
    } catch (const StateFileError& e) {
      throw py::value_error(std::string("simulate: ") + e.what());
    }
  }
  // (a new run: from the links' initial conditions, or a new phase from a saved state)
  SimulationSpec phase = sim;
  VecX y0;
  std::shared_ptr<const Model> in_parts;  // a new phase in the saved run's parts (theory.md 7.4)
  std::optional<AngleHistory> start_rows;
  if (!saved) {
    try {
      const ScenarioStart start = scenarioStart(cm->scenario, model);
      y0 = start.y;
      phase.start_time = start.t;
      in_parts = start.model;
      start_rows = start.rows;
    } catch (const StateFileError& e) {
      throw py::value_error(std::string("simulate: initial.state_file: ") + e.what());
    }
  }
  const Model& run_model = in_parts ? *in_parts : model;
  std::optional<OutputTable> parts_table;  // (its columns planned from the parts)
  if (in_parts) parts_table.emplace(run_model, sim.events);
  const OutputTable& table = parts_table ? *parts_table : cm->table;
  const size_t ncol = table.columns().size();
  // (a control law with nothing to command would never be called)
  const bool controllable = std::any_of(run_model.links.begin(), run_model.links.end(),
                                        [](const LinkModel& lm) { return lm.commandable(); });
  if (!control.is_none() && !controllable)
    throw py::value_error(
        "simulate: control is given, but the scenario has nothing to control (no controlled "
        "reel or attachment, no current given as a profile, no thruster or attitude hold)");
  CallbackState state;
  const LoadFunction load_fn = pythonLoads(loads, state);
  const ControlFunction control_fn = pythonControl(control, state);
  const std::string dir = out_dir.is_none() ? "" : out_dir.cast<std::string>();
  if (!out_dir.is_none() && dir.empty())
    throw py::value_error("simulate: out_dir is empty (None: no files)");
  RunRecorder recorder(run_model, table, phase, dir, scenario_label, /*keep_rows=*/true, load_fn,
                       control_fn);
  if (saved) recorder.continueFrom(saved->rows);
  if (start_rows) recorder.continueFrom(*start_rows);  // (a new phase's)
  SimulationResult r;
  bool interrupted = false, timed_out = false;
  const auto started = std::chrono::steady_clock::now();
  {
    py::gil_scoped_release release;
    SimulationCallbacks cb;
    cb.output = [&](double t, const double* y) {
      recorder.record(t, y);
      return !state.failed();
    };
    cb.model_changed = [&](const ModelChange& change) { recorder.changeModel(change); };
    cb.step = [&](double) {
      if (state.failed()) return false;
      const auto now = std::chrono::steady_clock::now();
      if (time_limit_s > 0.0 &&
          std::chrono::duration<double>(now - started).count() > time_limit_s) {
        timed_out = true;
        return false;
      }
      if (now - state.last_check < std::chrono::milliseconds(50)) return true;
      state.last_check = now;
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {
        state.error = py::error_already_set();
        interrupted = true;
        return false;
      }
      return true;
    };
    r = saved ? simulate(model, phase, saved->checkpoint, cb, load_fn, control_fn)
              : simulate(run_model, phase, y0, cb, load_fn, control_fn);
  }
  // A callback's exception ends the run, and the summary says so: a KeyboardInterrupt (in a
  // callback or at a signal check) as an interruption, any other as the run's error, named
  // (not the integrator's failure that the callback's NaN then causes).
  if (state.failed()) {
    if (state.error->matches(PyExc_KeyboardInterrupt)) {
      interrupted = true;  // (nothing failed: the integrator's error is the callback's NaN)
      r.ok = true;
      r.error.clear();
    } else {
      r.ok = false;
      const std::string type = py::str(state.error->type().attr("__name__"));
      const std::string text = py::str(state.error->value());
      r.error = "the Python " + state.raised_in + " callback raised " + type +
                (text.empty() ? "" : ": " + text);
    }
  }
  if (timed_out && !state.failed()) {  // (a limit of the caller's: the run did not finish)
    r.ok = false;
    std::ostringstream why;
    why << "the run's wall-clock limit of " << time_limit_s << " s passed at t = " << r.t_end
        << " s";
    r.error = why.str();
  }
  const std::string summary = recorder.finish(r, interrupted ? "SIGINT" : nullptr);
  if (state.failed()) throw std::move(*state.error);
  py::dict result;
  const std::vector<double>& data = recorder.rows();
  const py::ssize_t nrow = static_cast<py::ssize_t>(data.size() / ncol);
  result["data"] = array(data.data(), {nrow, static_cast<py::ssize_t>(ncol)});
  result["columns"] = table.columns();
  result["summary"] = summary;
  result["ok"] = r.ok;
  result["error"] = r.error;
  result["state_json"] =
      r.checkpoint && !interrupted
          ? py::object(
                py::str(stateJson(recorder.model(), phase, {*r.checkpoint, recorder.rowsAngles()})))
          : py::object(py::none());
  return result;
}

// geometry.bin's layout as GeometryReader checks it (the one reader of the format): the header,
// the record size and count, and where the records start; ValueError with the reason.
py::dict geometryLayout(const std::string& path) {
  try {
    const GeometryReader g(path);
    py::dict d;
    d["header_json"] = g.headerJson();
    d["record_doubles"] = g.recordSize();
    d["count"] = g.count();
    d["partial_record"] = g.partialRecord();
    d["data_offset"] = g.dataOffset();
    return d;
  } catch (const GeometryFileError& e) {
    throw py::value_error(e.what());
  }
}

}  // namespace

void bindSimulate(py::module_& m) {
  m.attr("geometry_format_version") = kGeometryFormatVersion;  // the version it reads
  m.def("geometry_layout", &geometryLayout, py::arg("path"),
        "geometry.bin checked: {'header_json', 'record_doubles', 'count', 'partial_record', "
        "'data_offset'} (ValueError if it is not one).");
  // (a folder in use, OutputBusyError, is a WriteError too)
  py::register_exception<WriteError>(m, "WriteError", PyExc_OSError);
  m.def("simulate", &simulateModel, py::arg("model"), py::arg("out_dir"), py::arg("loads"),
        py::arg("control"), py::arg("scenario_label"), py::arg("time_limit_s"),
        py::arg("initial_state"),
        "Runs the model (from initial_state, a saved run's state.json text, if not None); "
        "returns {'data', 'columns', 'summary' (JSON), 'ok', 'error', 'state_json' (None "
        "unless the run reached its end)}.");
}

}  // namespace tethys::python
