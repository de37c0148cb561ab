# A tether that breaks at its deployer during deployment (docs/scenario.md "Events", docs/theory.md
# 7.4), as TSS-1R's did at 19.7 km: a 500 kg satellite deployed upward from a pinned 100 t
# orbiter in a 300 km, 28.5 deg orbit, by a prescribed pay-out of 1 m/s from 1 km; the event
# `break` cuts the tether at its root (`at_xi: 0`) when the length reaches 19695 m, at 18695.0 s
# (where the profile reaches it). The satellite and the whole tether fly on as one free part,
# from the material's motion at the cut (T 3: the line paid out at 1 m/s moves on with it): 21.83
# m/s faster than the system's centre of mass, from a perigee at 318.1 km to an apogee at 431.7
# km (over the equatorial radius). The orbiter stays on its orbit (pinned).
#
# The rigid line's closed form: its centre of mass 18.10 km above the orbiter, moving with the
# orbit frame and along the line at 1 m/s, would reach 428.2 km from 318.1 km; with the pitch
# (-0.708 deg) and the swing (0.00320 deg/s, from the last two rows) the deployment leaves at
# the break, 431.7 km, within 0.03 km of the run (the line's stretch and bow left out). The
# energy balance, a trapezoid over the 20 s rows, closes better with a shorter output_interval_s:
# the freed tether's recoil is damped in spikes between rows. (Checked by scenario_headers_test.)
#
# Chosen here (nothing else is given): the paper's STSS tether (EA 61,645 N, 4.9 g/m, 0.5 %
# damping; tension-only: it goes slack when it breaks), the masses and inertias, the pay-out, the
# 30,000 s span.
name: tether-break
orbit: {altitude_km: 300, inclination_deg: 28.5, first_link: pinned}
links:
  - name: orbiter
    rigid:
      mass_kg: 100000
      inertia_kgm2: [1.2e6, 8.0e6, 8.2e6]
  - name: tether
    tether:
      ea_n: 61645
      density_kg_per_m: 0.0049
      damping: 0.005
      tension_only: true
      modes: {longitudinal: 1, in_plane: 1, out_of_plane: 1}
      length: {profile: linear, from_m: 1000, to_m: 20700, duration_s: 19700}
    initial: {longitudinal_m: equilibrium}
  - name: satellite
    rigid:
      mass_kg: 500
      inertia_kgm2: [300, 300, 300]
events:
  - name: break
    when: "tether.length_m >= 19695"
    actions: [{cut: {tether: tether, at_xi: 0}}]
simulation:
  duration_s: 30000
  output_interval_s: 20
  integrator: {method: explicit, rtol: 1.0e-9, atol: 1.0e-9}
