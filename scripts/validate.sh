#!/usr/bin/env bash
# make validate: runs the validation cases with build/tethys and regenerates docs/validation.md
# and its figures in docs/validation/. Not part of make test (a few minutes on 2 cores).
set -euo pipefail
cd "$(dirname "$0")/.."
T=build/tethys
W=build/validation
rm -rf "$W"
mkdir -p "$W" docs/validation
run() {  # name scenario [--set ...]
  local name=$1 scenario=$2
  shift 2
  echo "validate: $name"
  set +e
  $T run "$scenario" -o "$W/$name" --quiet "$@"
  local rc=$?
  set -e
  if [ $rc -ne 0 ] && [ $rc -ne 3 ]; then echo "validate: $name failed ($rc)"; exit 1; fi
  $T plot "$W/$name" > /dev/null
}
# The paper's figures.
for s in stss-3body-stationkeeping stss-3body-deployment stss-5body-deployment biceps-cartwheel-deployment \
         oedipus-spin stss-3body-retrieval; do
  run "$s" "scenarios/$s.yaml"
done
# Fig. 5's relative equilibria (docs/theory.md 12.4) and a run started at the first (stable) one.
$T equilibria scenarios/stss-3body-stationkeeping.yaml -o "$W/fig5-equilibria" > "$W/fig5-equilibria.txt"
# (the first stable one with the tether up, above the station)
mapfile -t EQ_SETS < <(/usr/bin/python3 -c 'import json, sys
eq = json.load(open(sys.argv[1]))["equilibria"]
up = [e for e in eq if e["taut"] and e["stable"] and abs(e["configuration"]["tether.pitch_deg"]) < 90]
for s in up[0]["run_with"]:
    print("--set"); print(s)' "$W/fig5-equilibria/equilibria.json")
run fig5-at-equilibrium scenarios/stss-3body-stationkeeping.yaml "${EQ_SETS[@]}"
# Fig. 6's frequencies against the frozen tether length.
$T modes scenarios/stss-3body-deployment.yaml --length-sweep tether:200:20000:30 \
  -o "$W/fig6-sweep" > "$W/fig6-sweep.txt"
# Controlled reels and attachments (docs/theory.md 5.1-5.4), a small sweep of the retrieval law's
# gains, and the libration without the attachment drive.
for s in stss-3body-controlled-retrieval stss-3body-tension-deployment offset-control-libration; do
  run "$s" "scenarios/$s.yaml"
done
# The environment's scenarios (docs/theory.md 11), and the drag case without its atmosphere.
for s in stss-3body-drag edt-deorbit edt-libration-control cubesat-drag-lifetime; do
  run "$s" "scenarios/$s.yaml"
done
# Lifetimes across the solar cycle (NRLMSISE-00, T 86): the EDT and the CubeSat at low, moderate
# and high activity (F10.7 and its mean, Ap), 40 days at most.
for level in low:70:4 moderate:150:15 high:250:40; do
  IFS=: read -r name f107 ap <<< "$level"
  for s in edt-deorbit cubesat-drag-lifetime; do
    run "$s-$name" "scenarios/$s.yaml" --set simulation.duration_s=3456000 \
      --set "environment.atmosphere={model: nrlmsise00, f107: $f107, f107a: $f107, ap: $ap}"
  done
done
# The libration limit's circuit without the limit, and with lower thresholds (T 83).
run edt-libration-control-unlimited scenarios/edt-libration-control.yaml \
  --set 'links.tape.tether.current={law: ohmic, resistance_ohm: 1000, max_current_a: 3}'
run edt-libration-control-10-20 scenarios/edt-libration-control.yaml \
  --set 'links.tape.tether.current.libration_limit={on_below_deg: 10, off_above_deg: 20}'
# Mission phases switched by events (docs/theory.md 7.3), and the same run locked at full speed.
run deploy-hold-retrieve scenarios/deploy-hold-retrieve.yaml
run deploy-hold-retrieve-hard-stop scenarios/deploy-hold-retrieve.yaml \
  --set 'events[0].when=tether.length_m >= 10000'
# A body released from its tether, and a tether cut at its deployer (docs/theory.md 7.4).
run momentum-exchange-release scenarios/momentum-exchange-release.yaml
run tether-break scenarios/tether-break.yaml
run tether-break-middle scenarios/tether-break.yaml --set 'events[0].actions=[{cut: {tether: tether, at_xi: 0.5}}]'
# A stationary spool's capstan brake, stepped by events, to a tie-off (docs/theory.md 5.6-5.7).
run stationary-spool-deployment scenarios/stationary-spool-deployment.yaml
run tracked-deployment scenarios/tracked-deployment.yaml
# A motor's reel and a thruster (docs/theory.md 5.8, 5.9), and the same reel without the thrust.
run thruster-assisted-deployment scenarios/thruster-assisted-deployment.yaml
run thruster-assisted-deployment-no-thrust scenarios/thruster-assisted-deployment.yaml \
  --set 'links.satellite.rigid.thrusters=[{name: inline, point_m: [1, 0, 0], direction: [1, 0, 0], thrust: 0}]'
# (without an atmosphere no link may declare drag)
run stss-3body-drag-off scenarios/stss-3body-drag.yaml --set "environment.atmosphere={model: none}" \
  --set "links.station.rigid.drag={cd: 0, area_m2: 0}" \
  --set "links.tether.tether.drag={cd: 0, diameter_m: 0}" \
  --set "links.subsatellite.rigid.drag={cd: 0, area_m2: 0}"
for c in 0.15 0.25 0.35; do
  for kd in 0.5 1.0 1.5; do
    run "retrieval-c$c-kd$kd" scenarios/stss-3body-controlled-retrieval.yaml \
      --set links.tether.tether.reel.law.rate_constant=$c --set links.tether.tether.reel.law.pitch_rate_gain=$kd
  done
done
run offset-control-off scenarios/offset-control-libration.yaml --set links.tether.attachment.control.stroke_m=[0,0,0]
run oedipus-nospin scenarios/oedipus-spin.yaml --set links.satellite1.initial.yaw_rate_deg_s=0 \
  --set links.tether.initial.yaw_rate_deg_s=0 --set links.satellite2.initial.yaw_rate_deg_s=0
# Conservation over 100 orbits: the station case without damping.
run conservation-100-orbits scenarios/stss-3body-stationkeeping.yaml --set links.tether.tether.damping=0 \
  --set simulation.duration_orbits=100 --set simulation.output_interval_s=60 \
  --set simulation.integrator.rtol=1e-11 --set simulation.integrator.atol=1e-11
run conservation-100-orbits-rtol-1e-12 scenarios/stss-3body-stationkeeping.yaml --set links.tether.tether.damping=0 \
  --set simulation.duration_orbits=100 --set simulation.output_interval_s=60 \
  --set simulation.integrator.rtol=1e-12 --set simulation.integrator.atol=1e-12
run conservation-100-orbits-free scenarios/stss-3body-stationkeeping.yaml --set links.tether.tether.damping=0 \
  --set orbit.first_link=free --set simulation.duration_orbits=100 --set simulation.output_interval_s=60 \
  --set simulation.integrator.rtol=1e-11 --set simulation.integrator.atol=1e-11
# Months of free flight (docs/theory.md 11.6): 1000 orbits free and undamped at the default
# tolerance, the reference orbit re-based (default) and never re-based.
for rb in 1 0; do
  run "free-flight-1000-orbits-rebase-$rb" scenarios/stss-3body-stationkeeping.yaml \
    --set links.tether.tether.damping=0 --set orbit.first_link=free \
    --set simulation.duration_orbits=1000 --set simulation.output_interval_s=600 \
    --set simulation.rebase_distance_m=$rb
done
# Small oscillations: libration (2 km rigid rod), longitudinal and transverse at 200 m, 1 km, 20 km.
run libration scenarios/stss-3body-stationkeeping.yaml --set links.tether.tether.modes.longitudinal=0 \
  --set links.tether.tether.modes.in_plane=0 --set links.tether.tether.modes.out_of_plane=0 \
  --set links.tether.tether.length.length_m=2000 --set links.tether.attachment.offset_m=[0,0,0] \
  --set links.subsatellite.rigid.center_of_mass_m=[0,0,0] --set links.subsatellite.rigid.inertia_kgm2=[1,1,1] \
  --set "links.tether.initial={pitch_deg: 1, roll_deg: 0.5}" --set "links.station.initial={}" \
  --set "links.subsatellite.initial={}" --set simulation.duration_orbits=6 --set simulation.output_interval_s=20
for L in 200 1000 20000; do
  run "modes-$L" scenarios/stss-3body-stationkeeping.yaml --set links.tether.tether.damping=0 \
    --set links.tether.tether.length.length_m=$L --set links.tether.attachment.offset_m=[0,0,0] \
    --set links.subsatellite.rigid.center_of_mass_m=[0,0,0] \
    --set "links.tether.initial={longitudinal_m: equilibrium, longitudinal_rate_m_s: [0.0001], in_plane_m: [0.01], out_of_plane_m: [0.01]}" \
    --set "links.station.initial={}" --set "links.subsatellite.initial={}" \
    --set simulation.duration_s=$((L < 5000 ? 1200 : 6000)) --set simulation.output_interval_s=$((L < 5000 ? 1 : 2))
done
# Convergence: modes per direction (Figs. 5 and 7) and integrator tolerance (Fig. 5).
zeros() { local k=$1 v=$2; local out="[$v"; for ((i = 1; i < k; i++)); do out="$out, 0"; done; echo "$out]"; }
for m in 1 2 3 5; do
  run "fig5-modes-$m" scenarios/stss-3body-stationkeeping.yaml \
    --set "links.tether.tether.modes={longitudinal: $m, in_plane: $m, out_of_plane: $m}" \
    --set "links.tether.initial={pitch_deg: 2, roll_deg: 1, longitudinal_m: equilibrium, in_plane_m: $(zeros $m 1), out_of_plane_m: $(zeros $m 1)}"
  run "fig7-modes-$m" scenarios/stss-5body-deployment.yaml \
    --set "links.tether1.tether.modes={longitudinal: $m, in_plane: $m, out_of_plane: $m}" \
    --set "links.tether2.tether.modes={longitudinal: $m, in_plane: $m, out_of_plane: $m}"
done
for tol in 1e-7 1e-11; do
  run "fig5-rtol-$tol" scenarios/stss-3body-stationkeeping.yaml --set simulation.integrator.rtol=$tol \
    --set simulation.integrator.atol=$tol \
    --set "links.tether.initial={pitch_deg: 2, roll_deg: 1, longitudinal_m: equilibrium, in_plane_m: [1], out_of_plane_m: [1]}"
done
# Slack of a light tether: the brake-deployed CubeSat line with 1, 2, 3 and 5 modes per direction.
for m in 1 2 3 5; do
  run "light-tether-modes-$m" scripts/cases/light-tether-deployment.yaml \
    --set "links.tether.tether.modes={longitudinal: $m, in_plane: $m, out_of_plane: $m}"
done
build/tethys check scripts/cases/light-tether-deployment.yaml | grep "^warning" > "$W/light-tether-check.txt"
# BICEPS (slack episodes) against the tolerance: angular momentum drift and the slack count.
for tol in 1e-10 1e-11 1e-12; do
  run "biceps-rtol-$tol" scenarios/biceps-cartwheel-deployment.yaml --set simulation.integrator.rtol=$tol \
    --set simulation.integrator.atol=$tol
done
# Independent cross-check (a lumped point-mass chain in Cartesian coordinates, tests only).
build/tests/cross_check_test | grep "cross-check" > "$W/cross_check.txt"
# Convergence of a longitudinal and a transverse frequency up to 10 modes (linearized engine).
build/tests/modal_integrals_test --gtest_filter='*Frequency*' | grep "modes:" > "$W/mode_convergence.txt"
# The viewer (tests/viewer) on every run above at full length, in headless chromium, and the
# 1001-link chain's frame rate over 10 s of playing.
bash scripts/install_deps.sh test
PYTHONPATH=build/python:tests/viewer:tests/support TETHYS_VALIDATION_DIR="$W" TETHYS_BUILD_DIR=build \
  /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/viewer/validate_views.py
PYTHONPATH=build/python:tests/viewer:tests/support TETHYS_BUILD_DIR=build TETHYS_FPS_SECONDS=10 \
  /usr/bin/python3 -m pytest -q -s -p no:cacheprovider tests/viewer/test_viewer.py -k 1001
/usr/bin/python3 scripts/validation_report.py "$W" docs
echo "validate: docs/validation.md and docs/validation/ regenerated"
