# Libration damping by moving the attachment point (docs/theory.md 5.4): a 500 kg subsatellite
# on a 2 km tether below a large gravity-gradient-stable platform, started at 5 deg of pitch and
# 2 deg of roll, its tether attachment driven along-track and across-track by the libration law
# (T 30):
#   d_cmd = d_0 + T_p^T L [0, -g_pd theta' / n, g_rd phi' / n],
# theta and phi the pitch and roll of the line from the nominal attachment to the subsatellite,
# through a servo (T 29) with a 10 m stroke. Linearised (T 31), the law adds the damping ratio
# sqrt(3) g / (2 l) = 0.087 to the pitch libration and 3 g / (4 l) = 0.075 to the roll libration
# for g = 200 m and a fast servo; through this scenario's 100 s servo (T 31 with T 29, 4 x 4 per
# axis) the damping ratios are 0.0520 (pitch) and 0.0377 (roll), and `tethys modes` at the
# relative equilibrium gives 0.0522 and 0.0379 (checked by scenario_headers_test). While the
# command exceeds the stroke the drive saturates (bang-bang, slower).
# Without the drive (attachment.control removed) the libration does not decay.
#
# Chosen here (nothing is given): the platform (300 t, inertia 1e10 kg m^2 about every axis: a
# platform whose attitude the drive's 40 N m barely turns; a gravity-gradient-stable one librates
# in pitch at up to sqrt(3) n, the tether's own frequency, and the drive pumps it: with
# diag(2.5e7, 1.5e8, 1.6e8) kg m^2 it swung by 28 deg), the subsatellite and tether of the STSS (EA 61645 N, 4.9 kg/km, 0.5 %
# damping), a pinned platform on the 289 km circular orbit, the attachment at the platform's
# centre of mass, a servo time constant of 100 s (slower than the tether's in-plane string mode,
# 220 s at 2 km, which a faster drive excites), 0.2 m/s and 0.005 m/s^2.
name: offset-control-libration
orbit: {altitude_km: 289, first_link: pinned}
links:
  - name: platform
    rigid:
      mass_kg: 300000
      inertia_kgm2: [1.0e10, 1.0e10, 1.0e10]
  - name: tether
    tether:
      ea_n: 61645
      density_kg_per_m: 0.0049
      damping: 0.005
      modes: {longitudinal: 1, in_plane: 1, out_of_plane: 1}
      length: {profile: constant, length_m: 2000}
    attachment:
      offset_m: [0, 0, 0]
      control:
        servo_time_constant_s: 100
        max_rate_m_s: 0.2
        max_accel_m_s2: 0.005
        stroke_m: [0, 10, 10]
        law: {type: libration_pd, pitch_gain_m: 0, pitch_rate_gain_m: 200, roll_gain_m: 0,
              roll_rate_gain_m: 200}
    initial: {pitch_deg: 5, roll_deg: 2, longitudinal_m: equilibrium}
  - name: subsatellite
    rigid:
      mass_kg: 500
      inertia_kgm2: [[200, 0, 0], [0, 400, 0], [0, 0, 400]]
simulation:
  duration_orbits: 6
  output_interval_s: 10
  integrator: {method: explicit, rtol: 1.0e-9, atol: 1.0e-9}
