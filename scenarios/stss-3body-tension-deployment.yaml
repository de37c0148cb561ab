# Deployment of the three-body STSS from 1 km to 20 km by a reel under tension control with the
# linear tension law of the Rupp type (docs/theory.md 5.3, T 24):
#   F_cmd = m n^2 [ 3 l_c + k_l (l - l_c) + k_r ldot / n + k_p l_c pitch ],
# where l_c(t) is the commanded length. The brake force is the reel's: the subsatellite is pulled
# out by the gravity gradient (3 m n^2 l at rest) and held back by the brake; the l equation
# (T 15) with the spool's inertia and friction (T 23) gives the pay-out.
#
# Chosen here (nothing is given): the STSS of Fig. 5 with offset d = (1, 0, 0) m, a pinned
# platform, paying out at 1 m/s at the start with the longitudinal mode at static equilibrium;
# l_c a smooth ramp from 1 km to 20 km over four orbits, then held (stationkeeping);
# (k_l, k_r, k_p) = (4, 3, 1); a 20 kg spool with 2 N s/m of viscous and 0.05 N of Coulomb
# friction; the brake force within [0.05, 200] N. The spool's viscous friction adds c / (m n) to
# the law's k_r, more than k_r itself, so that at fixed l_c = 20 km the dumbbell's closed loop
# with the spool (T 28a) has the roots -4.969, -0.378 +- 1.667 i and -0.199 (units of n; the law
# alone, T 28: -0.944 +- 2.109 i and -0.556 +- 0.503 i), and `tethys modes` with the tether's own
# mass and elasticity (Coulomb friction off) -4.539, -0.394 +- 1.681 i and -0.146. At rest the
# Coulomb friction, smoothed over 1e-3 m/s, damps far more (its slope F_c / v_c); paying out it
# is a constant force. (Checked by scenario_headers_test.) The law's mass m is the
# subsatellite's plus half the tether's at l_c, so that 3 m n^2 l_c is the static tension there:
# with the subsatellite's 500 kg alone, the law's equilibrium lies 6 km beyond l_c (the 98 kg
# tether's own gravity-gradient pull, 3 n^2 rho l^2 / 2, is 10 % of the total).
name: stss-3body-tension-deployment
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
        mode: tension
        max_length_m: 25000
        min_length_m: 100
        initial_rate_m_s: 1
        min_tension_n: 0.05
        max_tension_n: 200
        spool_mass_kg: 20
        viscous_n_s_per_m: 2
        coulomb_n: 0.05
        law:
          type: linear_tension
          commanded_length: {profile: smooth, from_m: 1000, to_m: 20000, duration_s: 21671.1}
          mass_kg: 549   # the subsatellite and half the 98 kg tether at l_c
          length_gain: 4
          rate_gain: 3
          pitch_gain: 1
    attachment: {offset_m: [1, 0, 0]}
    initial: {longitudinal_m: equilibrium}
  - name: subsatellite
    rigid:
      mass_kg: 500
      inertia_kgm2: [[200, 0, 0], [0, 400, 0], [0, 0, 400]]
      center_of_mass_m: [0.5, 0, 0]
simulation:
  duration_orbits: 8
  output_interval_s: 10
  integrator: {method: explicit, rtol: 1.0e-9, atol: 1.0e-9}
