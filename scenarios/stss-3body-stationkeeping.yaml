# Station keeping of the three-body space-station tethered satellite system (STSS): the paper's
# Fig. 5 ("Station-keeping dynamics of the three-body STSS with offset along the local horizontal,
# local vertical, and orbit normal directions").
#
# From the paper: platform 90 t with the inertia below (products included), 500 kg subsatellite
# diag(200, 400, 400) kg m^2, tether EA = 61,645 N, 4.9 kg/km, 0.5 % structural damping, one mode
# in each direction, l = 20 km held constant, 289 km circular orbit; all links start at 2 deg
# pitch and 1 deg roll; delta_x(0) = 14 m, delta_y(0) = delta_z(0) = 1 m; offset d = (1, 1, 1) m.
# Not in the paper, chosen here:
#  - the lever arm of the tether on the subsatellite ("fixed at an arbitrary point"): the
#    subsatellite's centre of mass sits 0.5 m beyond the attachment along its x axis (body axes),
#    a lever for the tension (with a sideways offset the body would swing about a tilted equilibrium);
#  - delta_y, delta_z are modal coordinates (the mid-length deflection is sqrt(2) delta);
#  - the platform's orbit is prescribed (pinned), the paper's reading of Lambda in R^3N;
#  - the time span (4 orbits) and the output interval.
name: stss-3body-stationkeeping
orbit: {altitude_km: 289, first_link: pinned}
links:
  - name: station
    rigid:
      mass_kg: 90000
      inertia_kgm2: [[1091430, -8135, 328108], [-8135, 8646050, 27116], [328108, 27116, 8286760]]
      center_of_mass_m: [0, 0, 0]
    initial: {pitch_deg: 2, roll_deg: 1}
  - name: tether
    tether:
      ea_n: 61645
      density_kg_per_m: 0.0049
      damping: 0.005
      modes: {longitudinal: 1, in_plane: 1, out_of_plane: 1}
      length: {profile: constant, length_m: 20000}
    attachment: {offset_m: [1, 1, 1]}
    initial: {pitch_deg: 2, roll_deg: 1, longitudinal_m: [14], in_plane_m: [1], out_of_plane_m: [1]}
  - name: subsatellite
    rigid:
      mass_kg: 500
      inertia_kgm2: [[200, 0, 0], [0, 400, 0], [0, 0, 400]]
      center_of_mass_m: [0.5, 0, 0]
    attachment: {offset_m: [0, 0, 0]}
    initial: {pitch_deg: 2, roll_deg: 1}
simulation:
  duration_orbits: 4
  output_interval_s: 10
  integrator: {method: explicit, rtol: 1.0e-9, atol: 1.0e-9}
