# Fig. 5's three-body STSS in the space environment (docs/theory.md 11): the station with its
# 20 km tether and subsatellite at 289 km, now with J2 and the Harris-Priester atmosphere, drag on
# both bodies and along the tether, and a free first link (the orbit decays; its reference is
# re-based as it goes, theory.md 11.6). What it shows: how fast the system sinks (environment.png:
# the osculating semi-major axis swings with J2's short-period terms while its mean over an orbit
# falls), and how drag trims the tether's pitch backwards (attitude.png), against the run with the
# atmosphere off (--set "environment.atmosphere={model: none}"), while the undamped station
# tumbles as in Fig. 5. docs/validation.md gives the day's decay and the trim: the pitch's mean
# fitted with the harmonics of the orbit rate, which J2's forced oscillation would otherwise leak
# into.
#
# From the paper (Fig. 5): the masses, inertias, tether EA = 61,645 N, 4.9 kg/km, 0.5 % structural
# damping, one mode per direction, l = 20 km, the offset (1, 1, 1) m, 289 km circular.
# Not in the paper, chosen here:
#  - the epoch (the equinox of 2026, noon: the Sun, and with it Harris-Priester's bulge, from it),
#    the inclination 51.6 deg (the ISS's), J2 (EGM96), Harris-Priester with n = 4 (between the low
#    and the polar inclination values), mean solar activity;
#  - drag: the station Cd 2.2 over 400 m^2 (its arrays and modules, attitude-independent), the
#    subsatellite Cd 2.2 over 1 m^2, the tether Cd 2.2 and 2.1 mm thick (4.9 kg/km of a
#    1440 kg/m^3 aramid);
#  - the subsatellite's lever arm (0.5 m along its x axis), the tether's initial stretch at its
#    equilibrium, the initial attitudes at 0 deg (the trim grows from there), one day.
name: stss-3body-drag
orbit: {altitude_km: 289, inclination_deg: 51.6, first_link: free}
environment:
  epoch: 2026-03-20T12:00:00Z
  gravity: {model: zonal, degree: 2}
  atmosphere: {model: harris_priester, bulge_exponent: 4}
links:
  - name: station
    rigid:
      mass_kg: 90000
      inertia_kgm2: [[1091430, -8135, 328108], [-8135, 8646050, 27116], [328108, 27116, 8286760]]
      center_of_mass_m: [0, 0, 0]
      drag: {cd: 2.2, area_m2: 400}
  - name: tether
    tether:
      ea_n: 61645
      density_kg_per_m: 0.0049
      damping: 0.005
      modes: {longitudinal: 1, in_plane: 1, out_of_plane: 1}
      length: {profile: constant, length_m: 20000}
      drag: {cd: 2.2, diameter_m: 0.0021}
    attachment: {offset_m: [1, 1, 1]}
    initial: {longitudinal_m: equilibrium}
  - name: subsatellite
    rigid:
      mass_kg: 500
      inertia_kgm2: [[200, 0, 0], [0, 400, 0], [0, 0, 400]]
      center_of_mass_m: [0.5, 0, 0]
      drag: {cd: 2.2, area_m2: 1}
    attachment: {offset_m: [0, 0, 0]}
simulation:
  duration_s: 86400
  output_interval_s: 30
  integrator: {method: explicit, rtol: 1.0e-9, atol: 1.0e-9}
