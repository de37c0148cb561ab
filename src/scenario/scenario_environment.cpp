// The `environment:` section of a scenario file (docs/scenario.md, "Environment";
// docs/theory.md 11). Every key is optional; the section's presence turns the environment on.
#include "scenario/yaml_reader.hpp"
#include "tethys/errors.hpp"

namespace tethys::detail {

EnvironmentSpec readEnvironment(Reader& r, const YAML::Node& n) {
  EnvironmentSpec e;
  e.enabled = true;
  if (n.IsNull()) return e;  // `environment:` alone: the epoch's Earth, point-mass gravity
  r.allowKeys(n, "environment",
              {"epoch", "gravity", "atmosphere", "magnetic_field", "tether_nodes"});
  if (const YAML::Node epoch = r.optional(n, "environment", "epoch"))
    e.epoch = r.text(epoch, "environment.epoch");
  if (const YAML::Node g = r.optional(n, "environment", "gravity")) {
    r.allowKeys(g, "environment.gravity", {"model", "degree"});
    if (const YAML::Node m = r.optional(g, "environment.gravity", "model"))
      e.gravity = r.choice<GravityModel>(
          m, "environment.gravity.model",
          {{"point_mass", GravityModel::kPointMass}, {"zonal", GravityModel::kZonal}});
    if (const YAML::Node d = r.optional(g, "environment.gravity", "degree"))
      e.zonal_degree = r.integer(d, "environment.gravity.degree");
  }
  if (const YAML::Node a = r.optional(n, "environment", "atmosphere")) {
    const std::string p = "environment.atmosphere";
    r.allowKeys(a, p,
                {"model", "density_kg_m3", "altitude_km", "scale_height_km", "bulge_exponent",
                 "corotating", "f107", "f107a", "ap", "space_weather"});
    AtmosphereSpec& at = e.atmosphere;
    at.model = r.choice<AtmosphereModel>(r.required(a, p, "model"), p + ".model",
                                         {{"exponential", AtmosphereModel::kExponential},
                                          {"table", AtmosphereModel::kTable},
                                          {"harris_priester", AtmosphereModel::kHarrisPriester},
                                          {"nrlmsise00", AtmosphereModel::kNrlmsise00},
                                          {"none", AtmosphereModel::kNone}});
    const bool exponential = at.model == AtmosphereModel::kExponential;
    if (exponential) {
      at.reference_density = r.requiredNumber(a, p, "density_kg_m3");
      at.reference_altitude = 1e3 * r.requiredNumber(a, p, "altitude_km");
      at.scale_height = 1e3 * r.requiredNumber(a, p, "scale_height_km");
    }
    if (at.model == AtmosphereModel::kHarrisPriester)
      at.bulge_exponent = r.number(a, p, "bulge_exponent", 2.0);
    if (const YAML::Node c = r.optional(a, p, "corotating"))
      at.corotating = r.boolean(c, p + ".corotating");
    for (const char* key : {"density_kg_m3", "altitude_km", "scale_height_km"})
      if (!exponential && a[key])
        r.fail(a[key], p + "." + key, "only the exponential model takes " + std::string(key));
    const bool msis = at.model == AtmosphereModel::kNrlmsise00;
    if (msis) {
      at.f107 = r.number(a, p, "f107", at.f107);
      at.f107a = r.number(a, p, "f107a", at.f107a);
      at.ap = r.number(a, p, "ap", at.ap);
      if (const YAML::Node f = r.optional(a, p, "space_weather")) {
        at.space_weather_file = r.text(f, p + ".space_weather");
        if (at.space_weather_file.empty())
          r.fail(f, p + ".space_weather", "expected a space-weather file (CelesTrak's CSV)");
        for (const char* key : {"f107", "f107a", "ap"})
          if (a[key])
            r.fail(a[key], p + "." + key,
                   "give the activity either as constants or by a space_weather file, not both");
      }
    }
    for (const char* key : {"f107", "f107a", "ap", "space_weather"})
      if (!msis && a[key])
        r.fail(a[key], p + "." + key,
               "only the nrlmsise00 model takes the solar and geomagnetic activity");
    if (at.model != AtmosphereModel::kHarrisPriester && a["bulge_exponent"])
      r.fail(a["bulge_exponent"], p + ".bulge_exponent",
             "only the harris_priester model has a diurnal bulge");
  }
  if (const YAML::Node m = r.optional(n, "environment", "magnetic_field")) {
    const std::string p = "environment.magnetic_field";
    r.allowKeys(m, p, {"model", "degree"});
    MagneticFieldSpec& f = e.magnetic_field;
    f.model = r.choice<MagneticFieldModel>(r.required(m, p, "model"), p + ".model",
                                           {{"igrf", MagneticFieldModel::kIgrf},
                                            {"axial_dipole", MagneticFieldModel::kAxialDipole},
                                            {"none", MagneticFieldModel::kNone}});
    if (const YAML::Node d = r.optional(m, p, "degree")) {
      if (f.model != MagneticFieldModel::kIgrf)
        r.fail(d, p + ".degree", "only the igrf model has a degree (1: the tilted dipole)");
      f.degree = r.integer(d, p + ".degree");
    }
  }
  if (const YAML::Node t = r.optional(n, "environment", "tether_nodes"))
    e.tether_nodes = r.integer(t, "environment.tether_nodes");
  return e;
}

TetherCurrentSpec readTetherCurrent(Reader& r, const YAML::Node& n, const std::string& path) {
  TetherCurrentSpec c;
  if (n.IsScalar()) {  // `current: 0.5`: a constant current [A]
    c.law = CurrentLaw::kProfile;
    c.current = Profile::constant(r.number(n, path));
    return c;
  }
  const YAML::Node law = r.required(n, path, "law");
  const std::string kind = r.text(law, path + ".law");
  if (kind == "constant") {
    r.allowKeys(n, path, {"law", "current_a", "libration_limit"});
    c.law = CurrentLaw::kProfile;
    c.current = Profile::constant(r.requiredNumber(n, path, "current_a"));
  } else if (kind == "table") {
    r.allowKeys(n, path, {"law", "times_s", "currents_a", "libration_limit"});
    c.law = CurrentLaw::kProfile;
    const std::vector<double> t = r.list(r.required(n, path, "times_s"), path + ".times_s");
    const std::vector<double> v = r.list(r.required(n, path, "currents_a"), path + ".currents_a");
    try {
      c.current = Profile::table(t, v);
    } catch (const SpecError& e) {  // the table's own check, located at its key
      r.fail(n, path, e.message());
    }
  } else if (kind == "ohmic") {
    r.allowKeys(n, path, {"law", "resistance_ohm", "max_current_a", "libration_limit"});
    c.law = CurrentLaw::kOhmic;
    c.resistance = r.requiredNumber(n, path, "resistance_ohm");
    c.max_current = r.number(n, path, "max_current_a", 0.0);
  } else {
    r.fail(law, path + ".law", "unknown current law '" + kind + "' (constant, table, ohmic)");
  }
  if (const YAML::Node lim = r.optional(n, path, "libration_limit")) {  // (theory.md 11.5, T 83)
    const std::string p = path + ".libration_limit";
    r.allowKeys(lim, p, {"on_below_deg", "off_above_deg", "switch"});
    c.libration_limit.enabled = true;
    if (const YAML::Node sw = r.optional(lim, p, "switch"))  // (T 83a)
      c.libration_limit.switched = r.boolean(sw, p + ".switch");
    c.libration_limit.on_below = r.requiredNumber(lim, p, "on_below_deg") * kDegToRad;
    c.libration_limit.off_above = r.requiredNumber(lim, p, "off_above_deg") * kDegToRad;
  }
  return c;
}

}  // namespace tethys::detail
