#include "paper_systems.hpp"

namespace tethys::testing {

SystemSpec stss3(double length_m, int modes, FirstLinkMode mode) {
  SystemSpec s;
  s.name = "stss3";
  s.orbit.semi_major_axis = kEarthRadius + 289e3;
  s.orbit.first_link = mode;
  LinkSpec station;
  station.name = "station";
  station.kind = LinkKind::kRigid;
  station.rigid.mass = 90000.0;
  station.rigid.inertia_cm << 1091430, -8135, 328108, -8135, 8646050, 27116, 328108, 27116, 8286760;
  LinkSpec tether;
  tether.name = "tether";
  tether.kind = LinkKind::kTether;
  tether.tether.ea = 61645.0;
  tether.tether.density = 4.9e-3;
  tether.tether.damping = 0.005;
  tether.tether.n_longitudinal = tether.tether.n_in_plane = tether.tether.n_out_of_plane = modes;
  tether.tether.length = Profile::constant(length_m);
  tether.attachment = VectorProfile::constant(Vec3(1, 1, 1));
  LinkSpec sub;
  sub.name = "subsatellite";
  sub.kind = LinkKind::kRigid;
  sub.rigid.mass = 500.0;
  sub.rigid.inertia_cm = Vec3(200, 400, 400).asDiagonal();
  sub.rigid.center_of_mass = Vec3(0.5, 0.2, 0.1);
  s.links = {station, tether, sub};
  return s;
}

SystemSpec biceps(double length_m, int modes, FirstLinkMode mode) {
  SystemSpec s = stss3(length_m, modes, mode);
  s.name = "biceps";
  for (int k : {0, 2}) {
    s.links[k].rigid.mass = 200.0;
    s.links[k].rigid.inertia_cm = Vec3(5.9, 36.6, 39.2).asDiagonal();
    s.links[k].rigid.center_of_mass.setZero();
  }
  s.links[1].tether.density = 3.0e-3;
  s.links[1].attachment = VectorProfile::constant(Vec3(0.78, 0, 0));
  s.links[0].name = "satellite1";
  s.links[2].name = "satellite2";
  return s;
}

SystemSpec loneBody(double altitude_m) {
  SystemSpec s;
  s.name = "body";
  s.orbit.semi_major_axis = kEarthRadius + altitude_m;
  s.orbit.first_link = FirstLinkMode::kFree;
  LinkSpec b;
  b.name = "body";
  b.rigid.mass = 1000.0;
  b.rigid.inertia_cm = Vec3(100.0, 300.0, 350.0).asDiagonal();
  b.initial.pitch = 1.0 * kDegToRad;
  s.links = {b};
  return s;
}

SystemSpec loneBodyUnderJ2(double e, double inc) {
  SystemSpec s = loneBody(700e3);
  s.orbit.eccentricity = e;
  s.orbit.inclination = inc;
  s.orbit.raan = 0.5;
  s.orbit.arg_perigee = 1.0;
  s.environment.enabled = true;
  s.environment.gravity = GravityModel::kZonal;
  s.environment.zonal_degree = 2;
  return s;
}

SystemSpec lightTetherPendulum(double length_m) {
  SystemSpec s = stss3(length_m, 0, FirstLinkMode::kPinned);
  s.links[0].rigid.center_of_mass.setZero();
  s.links[0].rigid.inertia_cm = Vec3(1e6, 1e6, 1e6).asDiagonal();
  s.links[1].tether.density = 1e-6;
  s.links[1].tether.damping = 0.0;
  s.links[1].attachment = VectorProfile::constant(Vec3::Zero());
  s.links[2].rigid.center_of_mass.setZero();
  s.links[2].rigid.inertia_cm = Vec3(1, 1, 1).asDiagonal();
  for (LinkSpec& l : s.links) l.initial = LinkInitial();
  return s;
}

}  // namespace tethys::testing
