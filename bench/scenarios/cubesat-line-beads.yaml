# The light line of bench/scenarios/cubesat-line.yaml as 10 beads (theory.md 15), stepped by the
# implicit method (scripts/bench_beads.py also runs it with 20 beads and with auto).
name: cubesat-line-beads
orbit: {altitude_km: 400, first_link: pinned}
links:
  - name: cubesat
    rigid: {mass_kg: 4, inertia_kgm2: [0.02, 0.02, 0.02]}
  - name: line
    tether:
      ea_n: 2.0e+4
      density_kg_per_m: 1.9e-4
      damping: 0.1
      model: beads
      beads: 10
      length: 1000
    initial: {pitch_deg: 10}
  - name: tip
    rigid: {mass_kg: 1, inertia_kgm2: [0.001, 0.001, 0.001]}
simulation:
  duration_orbits: 4
  output_interval_s: 10
  geometry_points: 0
  integrator: {method: implicit, rtol: 1.0e-7, atol: 1.0e-7}
