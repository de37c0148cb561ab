#!/usr/bin/env python3
"""Where one state-derivative evaluation spends its instructions, per stage and per link.

Usage: /usr/bin/python3 scripts/profile_hot_path.py [links = 101] [modes = 1] [evaluations = 2000]
Builds bench/profile_derivative.cpp (`tethys_profile`) in build-prof/ (-O3 -g), runs it under
valgrind's callgrind (instruction counts, deterministic: unlike times on a shared machine they
repeat exactly) and cachegrind (with a simulated 2 MiB last level, this machine's L2), and prints
a Markdown table of instructions per link per evaluation by stage. Writes
docs/performance/profile-N<links>-m<modes>.md.
"""
import os
import re
import subprocess
import sys

links = int(sys.argv[1]) if len(sys.argv) > 1 else 101
modes = int(sys.argv[2]) if len(sys.argv) > 2 else 1
evals = int(sys.argv[3]) if len(sys.argv) > 3 else 2000
build = "build-prof"
subprocess.run(["cmake", "-S", ".", "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=RelWithDebInfo",
                "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O3 -DNDEBUG -g", "-DTETHYS_BUILD_BENCH=ON",
                "-DTETHYS_BUILD_TESTS=OFF"], check=True, stdout=subprocess.DEVNULL)
subprocess.run(["cmake", "--build", build, "--target", "tethys_profile", "-j2"], check=True,
               stdout=subprocess.DEVNULL)
exe = os.path.join(build, "bench", "tethys_profile")
args = [exe, str(links), str(modes), str(evals)]
cg = os.path.join(build, "callgrind.out")
subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={cg}"] + args, check=True,
               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", cg], check=True, capture_output=True,
                     text=True).stdout

# Inclusive instruction counts of the stages (the largest entry per function name).
stages = [
    ("evaluateDerivative (all)", r"tethys::evaluateDerivative\("),
    ("positions (per link)", r"tethys::detail::linkPositions\("),
    ("  of which tether fields g, S, Pi (sin, cos, G C^T)", r"tethys::detail::tetherPositionFields\("),
    ("velocities", r"tethys::detail::linkVelocities\("),
    ("link terms: M, h, B", r"tethys::detail::linkTerms\("),
    ("  tether (force density, G C_f^T, M, strain, damping)", r"tethys::detail::tetherLinkTerms\("),
    ("  rigid", r"tethys::detail::rigidLinkTerms\("),
    ("per-link solve and joint elimination (outward)", r"tethys::detail::eliminateJoint\("),
    ("joint force and accelerations (inward)", r"tethys::detail::substituteJoint\("),
]
counts = {}
for line in ann.splitlines():
    m = re.match(r"\s*([\d,]+) \([^)]*\)\s+(\S.*)", line)
    if not m:
        continue
    n = int(m.group(1).replace(",", ""))
    for label, pat in stages:
        if re.search(pat, m.group(2)):
            counts[label] = max(counts.get(label, 0), n)
total = counts.get("evaluateDerivative (all)", 0)
per = links * evals

cache = subprocess.run(["valgrind", "--tool=cachegrind", "--cache-sim=yes", "--LL=2097152,16,64",
                        f"--cachegrind-out-file={os.path.join(build, 'cachegrind.out')}"] + args,
                       capture_output=True, text=True).stderr
def grab(key):
    m = re.search(key + r":\s+([\d,]+)", cache)
    return int(m.group(1).replace(",", "")) if m else 0
d1, ll, drefs = grab("D1  misses"), grab("LLd misses"), grab("D   refs")

lines = [f"`/usr/bin/python3 scripts/profile_hot_path.py {links} {modes} {evals}`: callgrind on "
         f"`tethys_profile {links} {modes} {evals}` ({links} links, {modes} mode(s) per direction, "
         f"{evals} evaluations; rigid bodies and tethers alternate).", "",
         "| stage | instructions per link per evaluation | share |", "| --- | --- | --- |"]
for label, _ in stages:
    if label in counts:
        lines.append(f"| {label} | {counts[label] / per:,.0f} | {100 * counts[label] / total:.0f} % |")
lines += ["", f"Cachegrind, whole run (set-up included), simulated 48 KiB L1d and 2 MiB last level: "
          f"{drefs / per:,.0f} data references, {d1 / per:.1f} L1d misses and {ll / per:.2f} "
          f"last-level misses per link per evaluation."]
text = "\n".join(lines) + "\n"
print(text)
os.makedirs("docs/performance", exist_ok=True)
with open(f"docs/performance/profile-N{links}-m{modes}.md", "w") as f:
    f.write(text)
