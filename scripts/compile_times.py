#!/usr/bin/python3
"""Where a build's compile time goes, from ninja's log (BUILD/.ninja_log): the CPU seconds of
each group of outputs (the library, the tests, the program, the Python module), the build's wall
time and the slowest translation units (docs/performance.md, "Compile time"). Read after a build from nothing (a
log of several builds counts each output's last one).

Usage: scripts/compile_times.py BUILD [--top 10]
"""
import argparse
import os


def group(output):
    if output.startswith(("CMakeFiles/tethys.dir/", "CMakeFiles/tethys_run_io.dir/")):
        return "the library"
    if output.startswith("tests/"):
        return "the tests"
    if output.startswith("CMakeFiles/tethys_app.dir/"):
        return "the program"
    if output.startswith("python/"):
        return "the Python module"
    return "links and the rest"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("build")
    p.add_argument("--top", type=int, default=10)
    args = p.parse_args()
    span = {}  # output -> (start, end) [ms] of its last build
    with open(os.path.join(args.build, ".ninja_log")) as f:
        for line in f:
            if line.startswith("#"):
                continue
            start, end, _, output, _ = line.rstrip("\n").split("\t")
            span[output] = (int(start), int(end))
    last = {output: (end - start) / 1000.0 for output, (start, end) in span.items()}
    totals = {}
    for output, seconds in last.items():
        totals[group(output)] = totals.get(group(output), 0.0) + seconds
    print(f"| {args.build} | CPU s |")
    print("| --- | --- |")
    for name, seconds in sorted(totals.items(), key=lambda kv: -kv[1]):
        print(f"| {name} | {seconds:.0f} |")
    print(f"| all | {sum(totals.values()):.0f} |")
    # The wall time from the first output's start to the last one's end (of each output's last
    # build: a build from nothing's wall time).
    wall = (max(e for _, e in span.values()) - min(s for s, _ in span.values())) / 1000.0
    print(f"\nwall: {wall:.0f} s")
    print()
    for output, seconds in sorted(last.items(), key=lambda kv: -kv[1])[:args.top]:
        print(f"{seconds:6.1f} s  {output}")


if __name__ == "__main__":
    main()
