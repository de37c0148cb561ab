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
      length: {profile: constant, length_m: 1000}
      tension_only: true
      reel:
        mode: rate
        max_length_m: 2000
        initial_rate_m_s: 0.1
        law: {type: exponential_rate, rate_constant: 0.5, final_length_m: 1500,
              pitch_gain: 0.5, pitch_rate_gain: 1.0}
    initial: {longitudinal_m: equilibrium}
  - name: sub
    rigid: {mass_kg: 500, inertia_kgm2: [200, 400, 400]}
simulation:
  duration_s: 100
  integrator: {rtol: 1.0e-9, atol: 1.0e-9}
events:
  - name: hold
    when: "tether.length_m >= 1002"
    actions: [{lock: tether}]
  - name: retrieve
    after: {event: hold, delay_s: 20}
    actions:
      - {set: {links.tether.tether.reel.law.final_length_m: 900, links.tether.tether.reel.max_rate_m_s: 0.2}}
      - {unlock: tether}
  - name: law
    time_s: 80
    actions: [{set: {links.tether.tether.reel.law.type: none}}]
