# The light line of docs/performance.md section 3a (scripts/bench_beads.py): a 4 kg CubeSat,
# pinned at 400 km, a 1 km line of 0.19 g/m (EA 20 kN, damping 0.1) and a 1 kg tip, pitched
# 10 deg, four orbits; as given a rigid tether (0/0/0 modes), which the benchmark also runs with
# 1/1/1 modes (--set); cubesat-line-beads.yaml is the same line of beads. Chosen for the benchmark (nothing else is given): the masses,
# the line, the damping, the pitch.
name: cubesat-line
orbit: {altitude_km: 400, first_link: pinned}
links:
  - name: cubesat
    rigid: {mass_kg: 4, inertia_kgm2: [0.02, 0.02, 0.02]}
  - name: line
    tether:
      ea_n: 2.0e+4
      density_kg_per_m: 1.9e-4
      damping: 0.1
      tension_only: true
      modes: {longitudinal: 0, in_plane: 0, out_of_plane: 0}
      length: 1000
    initial: {pitch_deg: 10}
  - name: tip
    rigid: {mass_kg: 1, inertia_kgm2: [0.001, 0.001, 0.001]}
simulation:
  duration_orbits: 4
  output_interval_s: 10
  geometry_points: 0
  integrator: {method: explicit, rtol: 1.0e-7, atol: 1.0e-7}
