#!/usr/bin/env python3
"""Issue 16's stiff benchmark: explicit against implicit on the 21-link chain, one orbit.

Usage: /usr/bin/python3 scripts/bench_stiff.py [build/tethys] [repetitions = 5]
For bench/scenarios/chain-21-3modes.yaml and chain-21-1mode.yaml: a reference run (explicit8 at
rtol = atol = 1e-12), then, interleaved `repetitions` times, each integrator and tolerance of
CONFIGS. The error is the largest difference over every output (10 s apart) and every body's and
tether's pitch, roll and yaw [deg] from the reference's. Prints, and writes to
docs/performance/stiff.md, a Markdown table with the median wall time (summary.json's
wall_time_s) and the median over the repetitions of each run's time over the time of the
`explicit` run at 1e-9 (the shipped default) made just before it.
"""
import json
import os
import statistics
import subprocess
import sys

import numpy as np
import pandas as pd

import machine  # (scripts/machine.py)

exe = sys.argv[1] if len(sys.argv) > 1 else "build/tethys"
reps = int(sys.argv[2]) if len(sys.argv) > 2 else 5
work = "build/bench_stiff"
SCENARIOS = ["chain-21-3modes", "chain-21-1mode"]
BASE = ("explicit", 1e-9)
CONFIGS = [BASE, ("explicit", 1e-6), ("implicit", 1e-5), ("implicit", 3e-6), ("implicit", 1e-6),
           ("auto", 3e-6), ("auto", 1e-9)]
TARGET_DEG = 1e-4  # the accuracy target for the libration angles


def run(scenario, method, tol, tag):
    d = os.path.join(work, f"{scenario}-{tag}")
    subprocess.run([exe, "run", f"bench/scenarios/{scenario}.yaml", "-o", d, "--quiet",
                    "--set", f"simulation.integrator.method={method}",
                    "--set", f"simulation.integrator.rtol={tol}",
                    "--set", f"simulation.integrator.atol={tol}"], check=True)
    with open(os.path.join(d, "summary.json")) as f:
        return d, json.load(f)


def angles(d):
    t = pd.read_csv(os.path.join(d, "timeseries.csv"))
    return t[[c for c in t.columns if c.endswith(("pitch_deg", "roll_deg", "yaw_deg"))]].to_numpy()


lines = [f"`/usr/bin/python3 scripts/bench_stiff.py`, {reps} interleaved repetitions, on {machine.describe()}. Error: max |angle - reference| over all outputs and every pitch, "
         "roll and yaw [deg]; reference explicit8 at 1e-12. Ratio: median over the repetitions of the "
         f"run's time over the {BASE[0]} {BASE[1]:g} run's just before it.", ""]
for scenario in SCENARIOS:
    ref_dir, _ = run(scenario, "explicit8", 1e-12, "reference")
    ref = angles(ref_dir)
    walls = {c: [] for c in CONFIGS}
    ratios = {c: [] for c in CONFIGS}
    last = {}
    for _ in range(reps):
        base_wall = None
        for c in CONFIGS:
            d, s = run(scenario, c[0], c[1], f"{c[0]}-{c[1]:g}")
            walls[c].append(s["wall_time_s"])
            if c == BASE:
                base_wall = s["wall_time_s"]
            ratios[c].append(s["wall_time_s"] / base_wall)
            last[c] = (d, s)
    lines += [f"**{scenario}** (bench/scenarios/{scenario}.yaml)", "",
              "| integrator | rtol = atol | error [deg] | energy balance | steps | RHS evaluations | "
              "Newton iterations | wall, median [s] | time / explicit 1e-9 |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for c in CONFIGS:
        d, s = last[c]
        err = float(np.max(np.abs(angles(d) - ref)))
        drift = s["energy_drift_rel"]
        lines.append(f"| {c[0]} | {c[1]:g} | {err:.2e}{'' if err <= TARGET_DEG else ' (> 1e-4)'} | "
                     f"{drift:.1e} | {s['steps']} | {s['rhs_evaluations']} | {s['newton_iterations']} | "
                     f"{statistics.median(walls[c]):.3f} | {statistics.median(ratios[c]):.3f} |")
    lines.append("")
text = "\n".join(lines)
print(text)
os.makedirs("docs/performance", exist_ok=True)
with open("docs/performance/stiff.md", "w") as f:
    f.write(text)
