// tethys._core: the library as the Python package (python/tethys/__init__.py) sees it. Scenarios
// are read by the same reader as the command line's (the same located errors, raised as
// tethys.ScenarioError), compiled to a model whose state derivative works on numpy arrays.
#include <pybind11/complex.h>
#include <pybind11/stl.h>

#include <cstring>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "run/run_results.hpp"
#include "tethys/modes.hpp"
#include "tethys/time_scales.hpp"
#include "tethys/version.hpp"

namespace tethys::python {

CompiledModel::CompiledModel(const LoadedScenario& sc)
    : scenario(sc),
      model(compileScenario(scenario)),
      workspace(model),
      table(model, scenario.spec.simulation.events) {}

py::array_t<double> stateArgument(const CompiledModel& m, const py::handle& y, const char* what) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(y);
  if (!a) throw py::type_error(std::string(what) + ": expected a sequence of numbers");
  if (a.ndim() != 1 || a.shape(0) != m.model.stateSize())
    throw py::value_error(std::string(what) + ": expected a vector of " +
                          std::to_string(m.model.stateSize()) +
                          " numbers (the model's state_size)");
  return a;
}

namespace {

// "file:line:column" from the right (a file name may hold ':'): line and column, or 0.
void splitLocation(const std::string& location, std::string& file, int& line, int& column) {
  file = location;
  line = column = 0;
  const auto c2 = location.rfind(':');
  if (c2 == std::string::npos || c2 == 0) return;
  const auto c1 = location.rfind(':', c2 - 1);
  if (c1 == std::string::npos) return;
  const std::string l = location.substr(c1 + 1, c2 - c1 - 1), c = location.substr(c2 + 1);
  const auto digits = [](const std::string& s) {
    return !s.empty() && s.size() < 9 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(l) || !digits(c)) return;
  file = location.substr(0, c1);
  line = std::stoi(l);
  column = std::stoi(c);
}

py::dict checkReport(const CompiledModel& m) {
  const Model& model = m.model;
  py::dict d;
  d["name"] = model.name;
  d["source"] = m.scenario.source;
  d["first_link"] = model.pinned() ? "pinned" : "free";
  d["semi_major_axis_m"] = model.orbit.semiMajorAxis();
  d["eccentricity"] = model.orbit.eccentricity();
  d["orbit_period_s"] = model.orbit.period();
  d["dof"] = model.nvel;
  d["state_size"] = model.stateSize();
  py::list links;
  double total = 0.0;
  for (const LinkModel& l : model.links) {
    py::dict e;
    e["name"] = l.name;
    e["kind"] = l.kindName();
    const double mass = l.initialMass();
    e["mass_kg"] = mass;
    total += mass;
    if (l.isBeads()) {  // (theory.md 15)
      e["beads"] = l.tether.beads;
      e["length"] = "constant";
    } else if (l.isTether()) {
      const auto& mi = l.tether.modal();
      e["modes"] = py::dict(py::arg("longitudinal") = mi.nx, py::arg("in_plane") = mi.ny,
                            py::arg("out_of_plane") = mi.nz);
      e["length"] = l.tether.length.isConstant() ? "constant" : "prescribed";
    } else if (l.rigid.deploys_tether >= 0) {
      e["deploys"] = model.links[l.rigid.deploys_tether].name;
    }
    links.append(e);
  }
  d["links"] = links;
  d["total_mass_kg"] = total;
  const StaticEstimates est = staticEstimates(m.scenario.spec.system);
  d["equilibrium_error"] =
      est.equilibrium_error.empty() ? py::object(py::none()) : py::str(est.equilibrium_error);
  py::list tethers, scales;
  for (const TetherEquilibrium& t : est.tethers)
    tethers.append(py::dict(py::arg("name") = t.name, py::arg("length_m") = t.length,
                            py::arg("stretch_tip_m") = t.stretch_tip,
                            py::arg("tension_base_n") = t.tension_base));
  for (const TimeScale& s : est.scales)
    scales.append(py::dict(py::arg("period_s") = s.period, py::arg("what") = s.what));
  d["static_equilibrium"] = tethers;
  d["time_scales"] = scales;
  const SimulationSpec& sim = m.scenario.spec.simulation;
  d["simulation"] = py::dict(
      py::arg("duration_s") = sim.duration, py::arg("output_interval_s") = sim.output_interval,
      py::arg("integrator") = sim.method == IntegratorMethod::kImplicit ? "implicit" : "explicit",
      py::arg("rtol") = sim.rtol, py::arg("atol") = sim.atol);
  return d;
}

py::array_t<double> derivative(CompiledModel& m, double t, const py::handle& y,
                               const py::object& out) {
  const py::array_t<double> state = stateArgument(m, y, "derivative: y");
  py::array_t<double> ydot;
  if (out.is_none()) {
    ydot = py::array_t<double>(m.model.stateSize());
  } else {
    ydot = py::array_t<double>::ensure(out);
    if (!ydot || ydot.ndim() != 1 || ydot.shape(0) != m.model.stateSize() ||
        !(ydot.flags() & py::array::c_style) || !ydot.writeable() || !out.is(ydot))
      throw py::value_error("derivative: out must be a writable contiguous float64 vector of " +
                            std::to_string(m.model.stateSize()) + " numbers");
  }
  // out may be y, or overlap it (derivative(t, y, out=y)): the evaluation reads y while it
  // writes out, so y is copied first.
  const double *y_begin = state.data(), *y_end = y_begin + state.size();
  const double *out_begin = ydot.data(), *out_end = out_begin + ydot.size();
  std::vector<double> copy;
  if (y_begin < out_end && out_begin < y_end) copy.assign(y_begin, y_end);
  const double* y_in = copy.empty() ? y_begin : copy.data();
  if (!evaluateDerivative(m.model, m.workspace, t, y_in, ydot.mutable_data()))
    throw py::value_error("derivative: the state is not finite");
  return ydot;
}

py::array_t<double> initialState(const CompiledModel& m) {
  const VecX y0 = scenarioInitialState(m.scenario, m.model);
  py::array_t<double> a(y0.size());
  std::memcpy(a.mutable_data(), y0.data(), sizeof(double) * y0.size());
  return a;
}

py::array_t<double> outputRow(CompiledModel& m, double t, const py::handle& y) {
  const py::array_t<double> state = stateArgument(m, y, "output_row: y");
  std::vector<double> row;
  m.table.row(m.model, m.workspace, t, state.data(), row);
  py::array_t<double> a(row.size());
  std::memcpy(a.mutable_data(), row.data(), sizeof(double) * row.size());
  return a;
}

// The linearization at (t, y) (docs/theory.md 12) and its modes, as Python data.
py::dict linearization(CompiledModel& m, double t, const py::handle& y) {
  const py::array_t<double> state = stateArgument(m, y, "linearize: y");
  const VecX y0 = Eigen::Map<const VecX>(state.data(), m.model.stateSize());
  const Linearization lin = linearize(m.model, t, y0);
  const std::vector<Mode> modes = naturalModes(lin);
  py::dict d;
  const auto n = static_cast<py::ssize_t>(lin.A.rows());
  py::array_t<double> A({n, n});
  for (py::ssize_t i = 0; i < n; ++i)
    for (py::ssize_t j = 0; j < n; ++j) A.mutable_at(i, j) = lin.A(i, j);
  d["A"] = A;
  d["names"] = lin.names;
  d["nq"] = lin.nq;
  d["na"] = lin.na;
  d["rates"] = std::vector<double>(lin.rates.data(), lin.rates.data() + lin.rates.size());
  d["active_limits"] = lin.active_limits;
  d["steps_across_limits"] = lin.steps_across_limits;
  const double n_orbit = m.model.orbit.meanMotion();
  py::list list;
  for (const Mode& mode : modes) {
    py::dict e;
    e["eigenvalue"] = mode.eigenvalue;
    e["frequency_rad_s"] = mode.frequency;
    e["frequency_over_n"] = mode.frequency / n_orbit;  // (as modes.json)
    e["period_s"] = mode.frequency > 0.0 ? py::object(py::float_(2.0 * kPi / mode.frequency))
                                         : py::object(py::none());
    e["growth_rate_1_s"] = mode.growth_rate;
    e["damping_ratio"] = mode.damping_ratio;
    e["participation"] = mode.participation;
    e["dominant"] = lin.participantName(mode.dominant);
    e["shape"] =
        std::vector<std::complex<double>>(mode.shape.data(), mode.shape.data() + mode.shape.size());
    list.append(e);
  }
  d["modes"] = list;
  return d;
}

// The relative equilibria from y and `starts` random starts (docs/theory.md 12.4), as Python
// data: what `tethys equilibria` prints.
py::dict equilibria(CompiledModel& m, double t, const py::handle& y, int starts,
                    unsigned long long seed) {
  const py::array_t<double> state = stateArgument(m, y, "equilibria: y");
  if (starts < 0 || starts > 100000)
    throw std::invalid_argument("equilibria: starts must be 0 to 100000");
  const VecX y0 = Eigen::Map<const VecX>(state.data(), m.model.stateSize());
  std::vector<VecX> all = {y0};
  for (VecX& s : randomStarts(m.model, t, y0, starts, seed)) all.push_back(std::move(s));
  EquilibriumSearch search;
  EquilibriumOptions options;  // (Ctrl-C between starts: KeyboardInterrupt)
  options.keep_going = [] {
    const py::gil_scoped_acquire gil;
    return PyErr_CheckSignals() == 0;
  };
  {
    const py::gil_scoped_release release;
    search = findEquilibria(m.model, t, all, options);
  }
  if (search.stopped) throw py::error_already_set();
  // The document equilibria.json holds (one serialization), with each equilibrium's state.
  py::dict out = py::module_::import("json").attr("loads")(
      equilibriaJson(m.model, t, search, m.scenario.source, static_cast<int>(all.size()), seed));
  const std::vector<size_t> order = equilibriumOrder(search);
  py::list list = out["equilibria"];
  for (size_t k = 0; k < order.size(); ++k) {
    const VecX& ye = search.distinct[order[k]].equilibrium.y;
    py::array_t<double> ya(ye.size());
    std::memcpy(ya.mutable_data(), ye.data(), sizeof(double) * ye.size());
    list[k]["y"] = ya;
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "tethys's C++ core (use the tethys package, not this module)";
  m.attr("__version__") = version();
  static py::exception<ScenarioError> scenario_error(m, "ScenarioError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ScenarioError& e) {
      py::object exc = py::handle(scenario_error.ptr())(e.what());
      std::string file;
      int line = 0, column = 0;
      splitLocation(e.location(), file, line, column);
      exc.attr("location") = e.location();
      exc.attr("key") = e.key();
      exc.attr("message") = e.message();
      exc.attr("file") = file;
      exc.attr("line") = line;
      exc.attr("column") = column;
      PyErr_SetObject(scenario_error.ptr(), exc.ptr());
    }
  });

  py::class_<LoadedScenario>(m, "Scenario")
      .def_property_readonly("name", [](const LoadedScenario& s) { return s.spec.system.name; })
      .def_property_readonly("source", [](const LoadedScenario& s) { return s.source; })
      .def_property_readonly("duration_s",
                             [](const LoadedScenario& s) { return s.spec.simulation.duration; })
      .def("locate", &LoadedScenario::locate, py::arg("key"));
  m.def(
      "load",
      [](const std::string& path, const std::vector<std::string>& overrides) {
        return loadScenario(path, overrides);
      },
      py::arg("path"), py::arg("overrides"));
  m.def(
      "parse",
      [](const std::string& text, const std::string& source,
         const std::vector<std::string>& overrides) {
        return parseScenario(text, source, overrides);
      },
      py::arg("text"), py::arg("source"), py::arg("overrides"));

  py::class_<CompiledModel, std::shared_ptr<CompiledModel>>(m, "Model")
      .def(py::init<const LoadedScenario&>(), py::arg("scenario"))
      .def_property_readonly("name", [](const CompiledModel& c) { return c.model.name; })
      .def_property_readonly("state_size",
                             [](const CompiledModel& c) { return c.model.stateSize(); })
      .def_property_readonly("dof", [](const CompiledModel& c) { return c.model.nvel; })
      .def_property_readonly("orbit_period_s",
                             [](const CompiledModel& c) { return c.model.orbit.period(); })
      .def_property_readonly("columns", [](const CompiledModel& c) { return c.table.columns(); })
      .def_property_readonly("units",
                             [](const CompiledModel& c) {
                               std::vector<std::string> u;
                               for (size_t i = 0; i < c.table.columns().size(); ++i)
                                 u.push_back(c.table.unit(static_cast<int>(i)));
                               return u;
                             })
      .def_property_readonly("link_names",
                             [](const CompiledModel& c) {
                               std::vector<std::string> names;
                               for (const LinkModel& l : c.model.links) names.push_back(l.name);
                               return names;
                             })
      .def("initial_state", &initialState)
      .def("derivative", &derivative, py::arg("t"), py::arg("y"), py::arg("out") = py::none())
      .def("output_row", &outputRow, py::arg("t"), py::arg("y"))
      .def("check", &checkReport)
      .def("linearize", &linearization, py::arg("t"), py::arg("y"))
      .def("equilibria", &equilibria, py::arg("t"), py::arg("y"), py::arg("starts"),
           py::arg("seed"));
  bindSimulate(m);
}

}  // namespace tethys::python
