# Uncontrolled retrieval of the three-body STSS from 20 km to 200 m in 3.5 orbits. The paper
# does not show it; its text says "In the case of retrieval (not shown here), the system becomes
# unstable if left uncontrolled".
#
# Chosen here (nothing is given): the STSS parameters of Fig. 5 with offset d = (1, 0, 0) m, all
# angles zero, the longitudinal mode at static equilibrium, a uniform retrieval rate (linear
# profile), a pinned platform. The tether pitch grows as it is reeled in (Coriolis) and the
# tension falls; when the strain anywhere becomes negative the tether is slack, which eq. (18)
# does not describe: the run stops there and says so (exit 3), keeping everything computed up
# to then. Set `links.tether.tether.tension_only=true` to continue through slack episodes.
name: stss-3body-retrieval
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
      length: {profile: linear, from_m: 20000, to_m: 200, duration_s: 18962.2}   # 3.5 orbits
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
