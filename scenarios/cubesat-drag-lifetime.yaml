# The lifetime of a CubeSat under drag alone (docs/theory.md 11.4, 11.8): a 4 kg 3U CubeSat with a
# deployed 2 m^2 drag sail, released at 500 km on a circular equatorial orbit, in an exponential
# atmosphere that turns with the Earth, falls to the reentry altitude (120 km,
# simulation.reentry_altitude_km) in a few weeks; the run ends there with status reentered and
# summary.json's lifetime_s.
# What it checks (docs/validation.md): the lifetime against the closed form of King-Hele's decay
# of a circular orbit in an exponential atmosphere, da/dt = -(Cd A/m) rho(a) sqrt(mu a) (1 -
# omega_E sqrt(a^3/mu))^2 (the co-rotating air's wind on a prograde equatorial orbit), integrated
# from 500 to 120 km. Equatorial, so that the height over the ellipsoid is r - R exactly and one
# scale height holds along the whole orbit; point-mass gravity, so that the orbit is a Kepler one
# (the mean elements are then the osculating ones).
#
# Chosen here (no paper): the CubeSat (4 kg, Cd 2.2 over the sail's 2 m^2, held face-on: a
# constant area; principal moments of a 1.4 m square sail on a 3U body), the atmosphere (Vallado's
# table 8-4 band at 500 km: rho0 = 6.967e-13 kg/m^3 and H = 63.822 km, held down to 120 km: a
# check of the closed form, not a forecast; for one, use the table or harris_priester models),
# the epoch (2027-01-01), 40 days at most.
name: cubesat-drag-lifetime
orbit: {altitude_km: 500, inclination_deg: 0, first_link: free}
environment:
  epoch: 2027-01-01T00:00:00Z
  gravity: {model: point_mass}
  atmosphere: {model: exponential, density_kg_m3: 6.967e-13, altitude_km: 500, scale_height_km: 63.822}
links:
  - name: cubesat
    rigid:
      mass_kg: 4
      inertia_kgm2: [0.35, 0.35, 0.68]
      drag: {cd: 2.2, area_m2: 2.0}
simulation:
  duration_s: 3456000
  output_interval_s: 60
  reentry_altitude_km: 120
