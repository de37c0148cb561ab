#!/usr/bin/env python3
"""Every shipped scenario end to end: wall time, right-hand-side evaluations, steps, real-time factor.

Usage: /usr/bin/python3 scripts/bench_scenarios.py [build/tethys] [repetitions = 5] [methods = explicit,explicit8]
Runs `tethys run` on scenarios/*.yaml `repetitions` times per integrator (the scenario's own
tolerances, outputs as the scenario sets them, written to build/bench_scenarios/), and prints a
Markdown table: the median wall time of the repetitions (`wall_time_s` of summary.json: the
integration with its outputs, not the process start), the counts of the last run, and
simulated time / median wall time. Writes the table to docs/performance/scenarios.md as well.
"""
import json
import os
import statistics
import subprocess
import sys

import machine  # (scripts/machine.py)

exe = sys.argv[1] if len(sys.argv) > 1 else "build/tethys"
reps = int(sys.argv[2]) if len(sys.argv) > 2 else 5
methods = (sys.argv[3] if len(sys.argv) > 3 else "explicit,explicit8").split(",")
work = "build/bench_scenarios"
scenarios = sorted(f for f in os.listdir("scenarios") if f.endswith(".yaml"))

rows = []
for method in methods:
    for scen in scenarios:
        name = scen[:-5]
        d = os.path.join(work, f"{name}-{method}")
        walls = []
        for _ in range(reps):
            p = subprocess.run([exe, "run", os.path.join("scenarios", scen), "-o", d, "--quiet",
                                "--set", f"simulation.integrator.method={method}"])
            if p.returncode not in (0, 3):  # 3: the run stopped on a reported physical event
                sys.exit(f"{scen}: tethys exited with {p.returncode}")
            with open(os.path.join(d, "summary.json")) as f:
                s = json.load(f)
            walls.append(s["wall_time_s"])
        wall = statistics.median(walls)
        if s["ok"]:
            status = "completed"
        else:  # e.g. "stopped at t = 17129.4 s: tether 'tether' went slack (strain ...": keep the event
            event = str(s["error"]).split(": ", 1)[-1].split(" (")[0]
            status = f"stopped at t = {s['t_end_s']:.0f} s: {event}"
        rows.append((name, method, s["dof"], s["t_end_s"], wall, min(walls), max(walls),
                     s["rhs_evaluations"], s["steps"], s["t_end_s"] / wall, status))

lines = [f"Medians of {reps} runs each, `/usr/bin/python3 scripts/bench_scenarios.py`, on {machine.describe()}; the scenarios' own tolerances.", "",
         "| scenario | integrator | dof | simulated [s] | wall, median [s] | wall, min-max [s] | RHS evaluations | steps | real-time factor | end |",
         "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
for r in rows:
    lines.append(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]:.0f} | {r[4]:.3f} | {r[5]:.3f}-{r[6]:.3f} | {r[7]} | {r[8]} | "
                 f"{r[9]:.2e} | {r[10]} |")
text = "\n".join(lines) + "\n"
print(text)
os.makedirs("docs/performance", exist_ok=True)
with open("docs/performance/scenarios.md", "w") as f:
    f.write(text)
