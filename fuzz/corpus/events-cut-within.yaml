name: t
orbit: {altitude_km: 400, first_link: free}
links:
  - name: hub
    rigid: {mass_kg: 2000, inertia_kgm2: [800, 900, 1000]}
    initial: {pitch_deg: 170}
  - name: upper
    tether:
      ea_n: 20000
      density_kg_per_m: 0.001
      modes: {longitudinal: 1, in_plane: 1, out_of_plane: 0}
      length: {profile: linear, from_m: 500, to_m: 900, duration_s: 400}
      tension_only: true
    initial: {pitch_deg: 170, longitudinal_m: equilibrium}
  - name: mid
    rigid: {mass_kg: 60, inertia_kgm2: [5, 6, 7]}
  - name: lower
    tether:
      ea_n: 20000
      density_kg_per_m: 0.001
      modes: {longitudinal: 1, in_plane: 0, out_of_plane: 0}
      length: {profile: constant, length_m: 300}
      tension_only: true
    initial: {pitch_deg: 170, longitudinal_m: equilibrium}
  - name: tip
    rigid: {mass_kg: 20, inertia_kgm2: [1, 1, 1]}
simulation:
  duration_s: 200
  integrator: {rtol: 1.0e-9, atol: 1.0e-9}
events:
  - name: break
    time_s: 50
    actions: [{cut: {tether: upper, at_xi: 0.35}}]
  - name: go
    when: "upper_tip_piece.pitch_deg crosses 175 upward"
    actions: [{release: tip}]
  - name: later
    after: {event: break, delay_s: 100}
    actions: [{cut: {tether: lower, at_xi: 0.5}}]
