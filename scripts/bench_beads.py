#!/usr/bin/env python3
"""A light line's cost by tether model (docs/performance.md section 3a).

Usage: /usr/bin/python3 scripts/bench_beads.py [build/tethys] [repetitions = 5]
bench/scenarios/cubesat-line.yaml (a 4 kg CubeSat, a 1 km line of 0.19 g/m, a 1 kg tip, four
orbits) as a rigid tether, with 1/1/1 assumed modes, and bench/scenarios/cubesat-line-beads.yaml
as 10 and 20 beads, by the integrators of CONFIGS, interleaved `repetitions` times. Prints, and
writes to docs/performance/beads.md, a Markdown table: the line's pitch at the end, the share of
rows flagged slack, the lowest root tension, steps, RHS evaluations, Newton iterations, the
median wall time (summary.json's wall_time_s) and the median over the repetitions of each run's
time over the rigid run's made just before it.
"""
import json
import os
import statistics
import subprocess
import sys

import pandas as pd

import machine  # (scripts/machine.py)

exe = sys.argv[1] if len(sys.argv) > 1 else "build/tethys"
reps = int(sys.argv[2]) if len(sys.argv) > 2 else 5
work = "build/bench_beads"
MODES = [f"links.line.tether.modes.{d}=1" for d in ("longitudinal", "in_plane", "out_of_plane")]
# (label, scenario, --set assignments)
CONFIGS = [
    ("rigid, explicit", "cubesat-line", []),
    ("1/1/1 modes, explicit", "cubesat-line", MODES),
    ("1/1/1 modes, implicit", "cubesat-line", MODES + ["simulation.integrator.method=implicit"]),
    ("10 beads, implicit", "cubesat-line-beads", []),
    ("20 beads, implicit", "cubesat-line-beads", ["links.line.tether.beads=20"]),
    ("10 beads, auto", "cubesat-line-beads", ["simulation.integrator.method=auto"]),
]
BASE = CONFIGS[0][0]


def run(label, scenario, sets):
    d = os.path.join(work, label.replace(" ", "").replace(",", "-").replace("/", ""))
    args = [exe, "run", f"bench/scenarios/{scenario}.yaml", "-o", d, "--quiet"]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True)
    with open(os.path.join(d, "summary.json")) as f:
        return d, json.load(f)


os.makedirs(work, exist_ok=True)
walls = {c[0]: [] for c in CONFIGS}
ratios = {c[0]: [] for c in CONFIGS}
last = {}
for _ in range(reps):
    base_wall = None
    for label, scenario, sets in CONFIGS:
        d, s = run(label, scenario, sets)
        walls[label].append(s["wall_time_s"])
        if label == BASE:
            base_wall = s["wall_time_s"]
        ratios[label].append(s["wall_time_s"] / base_wall)
        last[label] = (d, s)

lines = [f"`/usr/bin/python3 scripts/bench_beads.py`, {reps} interleaved repetitions, on "
         f"{machine.describe()}: bench/scenarios/cubesat-line.yaml and cubesat-line-beads.yaml "
         "(four orbits, rtol = atol = 1e-7). Ratio: median over the repetitions of the run's time "
         f"over the {BASE} run's just before it.", "",
         "| tether, integrator | pitch at the end [deg] | rows slack | lowest root tension [N] | "
         "steps | RHS evaluations | Newton iterations | wall, median [s] | time / rigid |",
         "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
for label, _, _ in CONFIGS:
    d, s = last[label]
    t = pd.read_csv(os.path.join(d, "timeseries.csv"))
    lines.append(f"| {label} | {t['line.pitch_deg'].iloc[-1]:.4f} | {t['line.slack'].mean():.1%} | "
                 f"{t['line.tension_base_n'].min():.3g} | {s['steps']} | {s['rhs_evaluations']} | "
                 f"{s['newton_iterations']} | {statistics.median(walls[label]):.3f} | "
                 f"{statistics.median(ratios[label]):.1f} |")
text = "\n".join(lines) + "\n"
print(text)
with open("docs/performance/beads.md", "w") as f:
    f.write(text)
