# Issue 16's stiff benchmark (docs/performance.md section 3, scripts/bench_stiff.py): 21 links, 11
# bodies of 100 kg and 10 tethers of 1 km (EA 20 kN, 5 g/m), 3 mode(s) per direction, pinned at
# 400 km, one orbit. Written by tests/support/chain_scenario.py chain_yaml(21, 5554, 10, modes=3)
# with no geometry file. Its fastest elastic mode is at 14 rad/s (third longitudinal).
name: chain-21-3modes
orbit: {altitude_km: 400, first_link: pinned}
links:
  - name: body0
    rigid: {mass_kg: 100, inertia_kgm2: [[20, 0, 0], [0, 30, 0], [0, 0, 40]]}
    initial: {pitch_deg: 1, roll_deg: 0.5}
  - name: tether0
    tether:
      ea_n: 20000
      density_kg_per_m: 0.005
      damping: 0.01
      modes: {longitudinal: 3, in_plane: 3, out_of_plane: 3}
      length: {profile: constant, length_m: 1000}
    initial: {pitch_deg: 2.3, roll_deg: 0.5, in_plane_m: [1, 0, 0], out_of_plane_m: [-0.3, 0, 0], longitudinal_m: equilibrium}
  - name: body1
    rigid: {mass_kg: 100, inertia_kgm2: [[20, 0, 0], [0, 30, 0], [0, 0, 40]]}
    initial: {pitch_deg: 1.2, roll_deg: 0.5}
  - name: tether1
    tether:
      ea_n: 20000
      density_kg_per_m: 0.005
      damping: 0.01
      modes: {longitudinal: 3, in_plane: 3, out_of_plane: 3}
      length: {profile: constant, length_m: 1000}
    initial: {pitch_deg: 2.9, roll_deg: 0.5, in_plane_m: [0.5, 0, 0], out_of_plane_m: [-0.3, 0, 0], longitudinal_m: equilibrium}
  - name: body2
    rigid: {mass_kg: 100, inertia_kgm2: [[20, 0, 0], [0, 30, 0], [0, 0, 40]]}
    initial: {pitch_deg: 1.4, roll_deg: 0.5}
  - name: tether2
    tether:
      ea_n: 20000
      density_kg_per_m: 0.005
      damping: 0.01
      modes: {longitudinal: 3, in_plane: 3, out_of_plane: 3}
      length: {profile: constant, length_m: 1000}
    initial: {pitch_deg: 2, roll_deg: 0.5, in_plane_m: [1.5, 0, 0], out_of_plane_m: [-0.3, 0, 0], longitudinal_m: equilibrium}
  - name: body3
    rigid: {mass_kg: 100, inertia_kgm2: [[20, 0, 0], [0, 30, 0], [0, 0, 40]]}
    initial: {pitch_deg: 1.6, roll_deg: 0.5}
  - name: tether3
    tether:
      ea_n: 20000
      density_kg_per_m: 0.005
      damping: 0.01
      modes: {longitudinal: 3, in_plane: 3, out_of_plane: 3}
      length: {profile: constant, length_m: 1000}
    initial: {pitch_deg: 2.6, roll_deg: 0.5, in_plane_m: [1, 0, 0], out_of_plane_m: [-0.3, 0, 0], longitudinal_m: equilibrium}
  - name: body4
    rigid: {mass_kg: 100, inertia_kgm2: [[20, 0, 0], [0, 30, 0], [0, 0, 40]]}
    initial: {pitch_deg: 1.1, roll_deg: 0.5}
  - name: tether4
    tether:
      ea_n: 20000
      density_kg_per_m: 0.005
      damping: 0.01
      modes: {longitudinal: 3, in_plane: 3, out_of_plane: 3}
      length: {profile: constant, length_m: 1000}
    initial: {pitch_deg: 3.2, roll_deg: 0.5, in_plane_m: [0.5, 0, 0], out_of_plane_m: [-0.3, 0, 0], longitudinal_m: equilibrium}
  - name: body5
    rigid: {mass_kg: 100, inertia_kgm2: [[20, 0, 0], [0, 30, 0], [0, 0, 40]]}
    initial: {pitch_deg: 1.3, roll_deg: 0.5}
  - name: tether5
    tether:
      ea_n: 20000
      density_kg_per_m: 0.005
      damping: 0.01
      modes: {longitudinal: 3, in_plane: 3, out_of_plane: 3}
      length: {profile: constant, length_m: 1000}
    initial: {pitch_deg: 2.3, roll_deg: 0.5, in_plane_m: [1.5, 0, 0], out_of_plane_m: [-0.3, 0, 0], longitudinal_m: equilibrium}
  - name: body6
    rigid: {mass_kg: 100, inertia_kgm2: [[20, 0, 0], [0, 30, 0], [0, 0, 40]]}
    initial: {pitch_deg: 1.5, roll_deg: 0.5}
  - name: tether6
    tether:
      ea_n: 20000
      density_kg_per_m: 0.005
      damping: 0.01
      modes: {longitudinal: 3, in_plane: 3, out_of_plane: 3}
      length: {profile: constant, length_m: 1000}
    initial: {pitch_deg: 2.9, roll_deg: 0.5, in_plane_m: [1, 0, 0], out_of_plane_m: [-0.3, 0, 0], longitudinal_m: equilibrium}
  - name: body7
    rigid: {mass_kg: 100, inertia_kgm2: [[20, 0, 0], [0, 30, 0], [0, 0, 40]]}
    initial: {pitch_deg: 1, roll_deg: 0.5}
  - name: tether7
    tether:
      ea_n: 20000
      density_kg_per_m: 0.005
      damping: 0.01
      modes: {longitudinal: 3, in_plane: 3, out_of_plane: 3}
      length: {profile: constant, length_m: 1000}
    initial: {pitch_deg: 2, roll_deg: 0.5, in_plane_m: [0.5, 0, 0], out_of_plane_m: [-0.3, 0, 0], longitudinal_m: equilibrium}
  - name: body8
    rigid: {mass_kg: 100, inertia_kgm2: [[20, 0, 0], [0, 30, 0], [0, 0, 40]]}
    initial: {pitch_deg: 1.2, roll_deg: 0.5}
  - name: tether8
    tether:
      ea_n: 20000
      density_kg_per_m: 0.005
      damping: 0.01
      modes: {longitudinal: 3, in_plane: 3, out_of_plane: 3}
      length: {profile: constant, length_m: 1000}
    initial: {pitch_deg: 2.6, roll_deg: 0.5, in_plane_m: [1.5, 0, 0], out_of_plane_m: [-0.3, 0, 0], longitudinal_m: equilibrium}
  - name: body9
    rigid: {mass_kg: 100, inertia_kgm2: [[20, 0, 0], [0, 30, 0], [0, 0, 40]]}
    initial: {pitch_deg: 1.4, roll_deg: 0.5}
  - name: tether9
    tether:
      ea_n: 20000
      density_kg_per_m: 0.005
      damping: 0.01
      modes: {longitudinal: 3, in_plane: 3, out_of_plane: 3}
      length: {profile: constant, length_m: 1000}
    initial: {pitch_deg: 3.2, roll_deg: 0.5, in_plane_m: [1, 0, 0], out_of_plane_m: [-0.3, 0, 0], longitudinal_m: equilibrium}
  - name: body10
    rigid: {mass_kg: 100, inertia_kgm2: [[20, 0, 0], [0, 30, 0], [0, 0, 40]]}
    initial: {pitch_deg: 1.6, roll_deg: 0.5}
simulation:
  duration_s: 5554
  output_interval_s: 10
  geometry_points: 0
