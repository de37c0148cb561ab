# A light tether deployed by a brake (make validate's "Slack of a light tether", docs/validation.md):
# a 4 kg CubeSat pays out a 0.19 g/m line (EA 21.5 kN: an ultra-high-molecular-weight
# polyethylene braid of 0.2 mm^2) from 20 m to 1 km with a 1 kg tip, under the linear tension law
# (docs/theory.md 5.3) with the brake's force within [0, 10] mN. The tensions are of a millinewton:
# the static strain T / EA is near 1e-7, so a longitudinal vibration of a particle speed of a
# fraction of a millimetre per second unloads the line somewhere. The study runs it with 1, 2, 3
# and 5 modes per direction.
name: light-tether-deployment
orbit: {altitude_km: 500, first_link: free}
links:
  - name: cubesat
    rigid: {mass_kg: 4, inertia_kgm2: [[0.02, 0, 0], [0, 0.03, 0], [0, 0, 0.03]]}
  - name: tether
    tether:
      ea_n: 21500
      density_kg_per_m: 0.00019
      damping: 0.005
      tension_only: true
      modes: {longitudinal: 1, in_plane: 1, out_of_plane: 1}
      length: {profile: constant, length_m: 20}
      reel:
        mode: tension
        max_length_m: 1100
        min_length_m: 5
        initial_rate_m_s: 0.3
        min_tension_n: 0
        max_tension_n: 0.01
        spool_mass_kg: 0.001
        law:
          type: linear_tension
          commanded_length: {profile: smooth, from_m: 20, to_m: 1000, duration_s: 11354}
          mass_kg: 1.1
          length_gain: 4
          rate_gain: 3
          pitch_gain: 1
    initial: {longitudinal_m: equilibrium}
  - name: tip
    rigid: {mass_kg: 1, inertia_kgm2: [[0.005, 0, 0], [0, 0.005, 0], [0, 0, 0.005]]}
simulation: {duration_orbits: 3, output_interval_s: 10}
