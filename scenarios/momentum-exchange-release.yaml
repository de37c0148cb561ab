# A capsule let go from a swinging tether (docs/scenario.md "Events", docs/theory.md 7.4): a
# 6000 kg platform in a 400 km circular orbit with a 30 kg capsule hanging 20 km below it, the
# tether swinging 20 deg about the local vertical; the capsule is released as the swing passes
# the vertical (`tether.pitch_deg crosses 180 upward`, at 824.7 s), when it moves fastest against
# the orbit. It takes the system's rotation (n r) less its swing (pitch rate x its 19.89 km from
# the centre of mass): 35.88 m/s slower than the centre of mass, and flies from an apogee at
# 380.1 km to a perigee at 216.6 km (over the equatorial radius), where a capsule reenters. The
# platform keeps the tether, which recoils slack and hangs again. summary.json lists both parts'
# orbits just after; the time series their centres of mass (`capsule.part_*`, `platform.part_*`).
#
# The rigid dumbbell's closed forms, a pendulum phi'' = -3 n^2 sin phi in phi = 2 pitch, give
# the release at a quarter period K(sin 20 deg) / (sqrt(3) n) = 826.7 s, the swing's rate at the
# vertical n sqrt(3) sin 20 deg, and from them the capsule's speed and perigee: the run agrees to
# 0.25 % in time, 0.11 % in delta-v and 0.09 % in the perigee's drop (163.49 km against 163.35
# km), the size of l/r = 0.3 %, the point mass's gravity beyond its gradient that the closed forms
# leave out. (Checked by scenario_headers_test.)
#
# Chosen here (nothing is given): the masses, a light 20 km line (EA 20 kN, 0.2 g/m, 1 % damping,
# tension-only: it goes slack when let go), the longitudinal mode at static equilibrium, a free
# platform, the 2-orbit span.
name: momentum-exchange-release
orbit: {altitude_km: 400, first_link: free}
links:
  - name: platform
    rigid:
      mass_kg: 6000
      inertia_kgm2: [4000, 12000, 12000]
    initial: {pitch_deg: 160}
  - name: tether
    tether:
      ea_n: 20000
      density_kg_per_m: 0.0002
      damping: 0.01
      tension_only: true
      modes: {longitudinal: 1, in_plane: 1, out_of_plane: 1}
      length: {profile: constant, length_m: 20000}
    initial: {pitch_deg: 160, longitudinal_m: equilibrium}
  - name: capsule
    rigid:
      mass_kg: 30
      inertia_kgm2: [1, 1, 1]
    initial: {pitch_deg: 160}
events:
  - name: release
    when: "tether.pitch_deg crosses 180 upward"
    actions: [{release: capsule}]
simulation:
  duration_orbits: 2
  output_interval_s: 10
  integrator: {method: explicit, rtol: 1.0e-9, atol: 1.0e-9}
