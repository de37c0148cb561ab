name: t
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
      modes: {longitudinal: 1, in_plane: 1, out_of_plane: 1}
      length: {profile: constant, length_m: 20000}
    attachment: {offset_m: [1, 1, 1]}
    initial: {pitch_deg: 3}
  - name: sub
    rigid: {mass_kg: 500, inertia_kgm2: [200, 400, 400]}
simulation:
  duration_s: 100
  integrator: {rtol: 1.0e-9, atol: 1.0e-9}
initial: equilibrium
