// The `environment:` section of a scenario file (docs/scenario.md, "Environment";
// docs/theory.md 11). Every key is optional; the section's presence turns the environment on.
#include "yaml_reader.hpp"

namespace tethys::detail {

EnvironmentSpec readEnvironment(Reader& r, const YAML::Node& n) {
  EnvironmentSpec e;
  e.enabled = true;
  if (n.IsNull()) return e;  // `environment:` alone: the epoch's Earth, point-mass gravity
  r.allowKeys(n, "environment", {"epoch", "gravity", "atmosphere", "tether_nodes"});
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
                 "corotating"});
    AtmosphereSpec& at = e.atmosphere;
    at.model = r.choice<AtmosphereModel>(r.required(a, p, "model"), p + ".model",
                                         {{"exponential", AtmosphereModel::kExponential},
                                          {"table", AtmosphereModel::kTable},
                                          {"harris_priester", AtmosphereModel::kHarrisPriester},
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
    if (at.model != AtmosphereModel::kHarrisPriester && a["bulge_exponent"])
      r.fail(a["bulge_exponent"], p + ".bulge_exponent",
             "only the harris_priester model has a diurnal bulge");
  }
  if (const YAML::Node t = r.optional(n, "environment", "tether_nodes"))
    e.tether_nodes = r.integer(t, "environment.tether_nodes");
  return e;
}

}  // namespace tethys::detail
