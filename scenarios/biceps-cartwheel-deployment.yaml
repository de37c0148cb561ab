# Cartwheeling deployment of the three-body BICEPS configuration, 10 m -> 1 km in one orbit at an
# initial cartwheel rate of 5 deg/s: the paper's Fig. 8 ("Cartwheeling dynamics with deployment
# for the three-body BICEPS configuration with offset along the local vertical direction").
#
# From the paper: two 200 kg bodies, diag(5.9, 36.6, 39.2) kg m^2; tether EA = 61,645 N,
# 3.0 kg/km, 0.5 % damping; alpha(0) = 2 deg and alphadot(0) = 5 deg/s for all links, beta(0) =
# 1 deg, delta_x(0) = 1.15e-3 m, delta_y = delta_z = 0, d_x(0) = 0.78 m; l = 10 m -> 1 km in one
# orbit. The cartwheel rate falls as 1/l^2 (angular momentum) until the system librates.
# Not in the paper, chosen here:
#  - the orbit: 289 km circular, as for the STSS;
#  - the first body moves freely (its orbit coupled to the system: the two bodies are equal) and
#    carries the stowed tether;
#  - a uniform deployment rate (linear profile, 0.183 m/s) and one mode per direction;
#  - the second body is attached at its centre of mass; the time span (1.5 orbits);
#  - the tether is tension-only (`tension_only: true`): with the paper's initial conditions its
#    mid-span strain reaches zero after about 6 minutes (the paper warns that cartwheeling can
#    leave the tether slack), and a taut-only model would stop there.
name: biceps-cartwheel-deployment
orbit: {altitude_km: 289, first_link: free}
links:
  - name: satellite1
    rigid:
      mass_kg: 200
      inertia_kgm2: [5.9, 36.6, 39.2]
    initial: {pitch_deg: 2, roll_deg: 1, pitch_rate_deg_s: 5}
  - name: tether
    tether:
      ea_n: 61645
      density_kg_per_m: 0.003
      damping: 0.005
      tension_only: true
      modes: {longitudinal: 1, in_plane: 1, out_of_plane: 1}
      length: {profile: linear, from_m: 10, to_m: 1000, duration_s: 5417.76}   # one orbit
    attachment: {offset_m: [0.78, 0, 0]}
    initial: {pitch_deg: 2, roll_deg: 1, pitch_rate_deg_s: 5, longitudinal_m: [1.15e-3]}
  - name: satellite2
    rigid:
      mass_kg: 200
      inertia_kgm2: [5.9, 36.6, 39.2]
    initial: {pitch_deg: 2, roll_deg: 1, pitch_rate_deg_s: 5}
simulation:
  duration_orbits: 1.5
  output_interval_s: 5
  integrator: {method: explicit, rtol: 1.0e-9, atol: 1.0e-9}
