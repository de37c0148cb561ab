// The `environment:` section of a scenario file (docs/scenario.md, "Environment";
// docs/theory.md 11). Every key is optional; the section's presence turns the environment on.
#include "yaml_reader.hpp"

namespace tethys::detail {

EnvironmentSpec readEnvironment(Reader& r, const YAML::Node& n) {
  EnvironmentSpec e;
  e.enabled = true;
  if (n.IsNull()) return e;  // `environment:` alone: the epoch's Earth, point-mass gravity
  r.allowKeys(n, "environment", {"epoch", "gravity", "tether_nodes"});
  if (const YAML::Node epoch = r.optional(n, "environment", "epoch"))
    e.epoch = r.text(epoch, "environment.epoch");
  if (const YAML::Node g = r.optional(n, "environment", "gravity")) {
    r.allowKeys(g, "environment.gravity", {"model", "degree"});
    if (const YAML::Node m = r.optional(g, "environment.gravity", "model")) {
      const std::string v = r.text(m, "environment.gravity.model");
      if (v == "point_mass")
        e.gravity = GravityModel::kPointMass;
      else if (v == "zonal")
        e.gravity = GravityModel::kZonal;
      else
        r.fail(m, "environment.gravity.model", "expected point_mass or zonal, got '" + v + "'");
    }
    if (const YAML::Node d = r.optional(g, "environment.gravity", "degree"))
      e.zonal_degree = r.integer(d, "environment.gravity.degree");
  }
  if (const YAML::Node t = r.optional(n, "environment", "tether_nodes"))
    e.tether_nodes = r.integer(t, "environment.tether_nodes");
  return e;
}

}  // namespace tethys::detail
