# Deployment of both tethers of the five-body STSS (double pendulum) from 200 m to 20 km in 3.5
# orbits: the paper's Fig. 7 ("Deployment dynamics of the five-body STSS with offset along the
# local vertical direction").
#
# From the paper: STSS parameters; alpha_1 = alpha_2 = alpha_t1 = 2 deg, alpha_3 = alpha_t2 =
# 2.5 deg, all rolls 1 deg; delta_2 = delta_4 = (1.304e-3, 0, 0) m; d_2 = d_4 = (1, 0, 0) m;
# both tethers 0.2 -> 20 km in 3.5 orbits; the end satellite is attached at its centre of mass.
# Not in the paper, chosen here:
#  - both subsatellites are 500 kg, diag(200, 400, 400) kg m^2 (the second mass is not given);
#  - the middle satellite's centre of mass is at the end of the first tether (c = 0), the second
#    tether is attached 1 m from it along its x axis (d_4); the end satellite has c = 0;
#  - uniform deployment rates (linear profiles); the longitudinal modes start at the static
#    equilibrium computed by tethys; the middle satellite carries the stowed second tether;
#  - a pinned platform; the time span (4 orbits).
name: stss-5body-deployment
orbit: {altitude_km: 289, first_link: pinned}
links:
  - name: station
    rigid:
      mass_kg: 90000
      inertia_kgm2: [[1091430, -8135, 328108], [-8135, 8646050, 27116], [328108, 27116, 8286760]]
    initial: {pitch_deg: 2, roll_deg: 1}
  - name: tether1
    tether:
      ea_n: 61645
      density_kg_per_m: 0.0049
      damping: 0.005
      modes: {longitudinal: 1, in_plane: 1, out_of_plane: 1}
      length: {profile: linear, from_m: 200, to_m: 20000, duration_s: 18962.2}
    attachment: {offset_m: [1, 0, 0]}
    initial: {pitch_deg: 2, roll_deg: 1, longitudinal_m: equilibrium}
  - name: satellite2
    rigid:
      mass_kg: 500
      inertia_kgm2: [[200, 0, 0], [0, 400, 0], [0, 0, 400]]
    initial: {pitch_deg: 2, roll_deg: 1}
  - name: tether2
    tether:
      ea_n: 61645
      density_kg_per_m: 0.0049
      damping: 0.005
      modes: {longitudinal: 1, in_plane: 1, out_of_plane: 1}
      length: {profile: linear, from_m: 200, to_m: 20000, duration_s: 18962.2}
    attachment: {offset_m: [1, 0, 0]}
    initial: {pitch_deg: 2.5, roll_deg: 1, longitudinal_m: equilibrium}
  - name: satellite3
    rigid:
      mass_kg: 500
      inertia_kgm2: [[200, 0, 0], [0, 400, 0], [0, 0, 400]]
    initial: {pitch_deg: 2.5, roll_deg: 1}
simulation:
  duration_orbits: 4
  output_interval_s: 10
  integrator: {method: explicit, rtol: 1.0e-9, atol: 1.0e-9}
