# Deployment of the three-body STSS from 200 m to 20 km in 3.5 orbits: the paper's Fig. 6
# ("Deployment dynamics of the three-body STSS with offset along the local vertical direction").
#
# From the paper: the STSS parameters of Fig. 5; all angles and rates zero; delta_x(0) =
# 1.304e-3 m (the static stretch at 200 m), delta_y(0) = delta_z(0) = 0; offset d = (1, 0, 0) m;
# l = 0.2 -> 20 km in 3.5 orbits.
# Not in the paper, chosen here:
#  - the deployment law: a uniform rate (linear profile, 1.044 m/s), the likely reading (it gives
#    the tether pitch of about 50 deg that the text reports); it stops abruptly at 3.5 orbits;
#  - the longitudinal mode starts at the static equilibrium computed by tethys (1.317e-3 m here,
#    with this lever geometry) instead of the paper's 1.304e-3 m;
#  - the subsatellite's lever arm (its centre of mass 0.5 m beyond the attachment);
#  - the platform's orbit is prescribed (pinned): the station carries the stowed tether as a
#    point mass at the deployer, so total mass is conserved;
#  - the time span: 4 orbits (half an orbit after deployment ends).
name: stss-3body-deployment
orbit: {altitude_km: 289, first_link: pinned}
links:
  - name: station
    rigid:
      mass_kg: 90000
      inertia_kgm2: [[1091430, -8135, 328108], [-8135, 8646050, 27116], [328108, 27116, 8286760]]
  - name: tether
    tether:
      ea_n: 61645
      density_kg_per_m: 0.0049
      damping: 0.005
      modes: {longitudinal: 1, in_plane: 1, out_of_plane: 1}
      length: {profile: linear, from_m: 200, to_m: 20000, duration_s: 18962.2}   # 3.5 orbits
    attachment: {offset_m: [1, 0, 0]}
    initial: {longitudinal_m: equilibrium}
  - name: subsatellite
    rigid:
      mass_kg: 500
      inertia_kgm2: [[200, 0, 0], [0, 400, 0], [0, 0, 400]]
      center_of_mass_m: [0.5, 0, 0]
simulation:
  duration_orbits: 4
  output_interval_s: 10
  integrator: {method: explicit, rtol: 1.0e-9, atol: 1.0e-9}
