# One run, three phases switched by events (docs/scenario.md "Events", docs/theory.md 7.3): the
# three-body STSS deployed from 1 km to 10 km, held there for an orbit with its reel locked,
# then retrieved to 250 m, by one reel under rate control with the exponential length-rate law
# (theory.md 5.3, T 25):
#   ldot_cmd = n [ -c (l - l_f) + l (k_p (pitch - pitch_ref) + k_d pitch' / n) ].
# Deployment: c = 0.5 towards l_f = 10.1 km, the command clipped by the reel to 1.5 m/s, so a
# uniform pay-out that slows exponentially near the end; the servo's acceleration limit makes
# the rate lag the law's there, so the tether passes l_f before it stops. `deployed` locks the
# reel once the pay-out has slowed below 0.02 m/s (at 1.73 orbits and 10.44 km: a stop at once,
# whose energy summary.json reports), not at a length: locked at full speed, the 500 kg
# subsatellite's momentum snaps the elastic tether (at 0.66 m/s the tension jumps from 22 N to
# 60 N and the rebound goes slack within 40 s). An orbit later `retrieve` sets the law of the
# controlled retrieval (c = 0.25 towards l_f = 200 m, stss-3body-controlled-retrieval.yaml) and
# unlocks the reel, which starts from rest; `in` stops the run at 250 m, at 6.40 orbits. The
# tension stays above 0.49 N throughout. (Checked by scenario_headers_test.)
#
# Chosen here (nothing is given): the STSS of Fig. 5 with offset d = (1, 0, 0) m, a pinned
# platform, the longitudinal mode at static equilibrium; the pitch gains k_p = 0.5, k_d = 1.0 of
# the controlled retrieval in both phases; the servo's 100 s time constant and 5e-4 m/s^2.
name: deploy-hold-retrieve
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
      length: {profile: constant, length_m: 1000}
      reel:
        mode: rate
        max_length_m: 11000
        min_length_m: 150
        servo_time_constant_s: 100
        max_rate_m_s: 1.5
        max_accel_m_s2: 0.0005
        law: {type: exponential_rate, rate_constant: 0.5, final_length_m: 10100,
              pitch_gain: 0.5, pitch_rate_gain: 1.0}
    attachment: {offset_m: [1, 0, 0]}
    initial: {longitudinal_m: equilibrium}
  - name: subsatellite
    rigid:
      mass_kg: 500
      inertia_kgm2: [[200, 0, 0], [0, 400, 0], [0, 0, 400]]
      center_of_mass_m: [0.5, 0, 0]
simulation:
  duration_orbits: 12
  output_interval_s: 10
  integrator: {method: explicit, rtol: 1.0e-9, atol: 1.0e-9}
events:
  - name: deployed
    when: "tether.length_rate_m_s crosses 0.02 downward"
    actions: [{lock: tether}]
  - name: retrieve
    after: {event: deployed, delay_s: 5420}
    actions:
      - set:
          links.tether.tether.reel.law.rate_constant: 0.25
          links.tether.tether.reel.law.final_length_m: 200
      - {unlock: tether}
  - name: in
    when: "tether.length_m <= 250"
    actions: [stop]
