#!/usr/bin/python3
"""Two builds of the profiling driver against each other: paired runs.

Times `tethys_profile LINKS MODES EVALS [REEL ENVIRONMENT]` of build A and of build B back to
back, REPS times (the order alternating), and prints each one's median and the median over the
pairs of B's time over A's (docs/performance.md 6). Made for A = the library as an executable's
code (-fPIE, the compiler's default) and B = position-independent (-fPIC
-fno-semantic-interposition), which the program, the tests and the Python module share; and for
a version of the code against the one before it (the same arguments: the drivers' checksums,
printed, say whether the arithmetic changed).

Usage: scripts/pic_ratio.py A/bench/tethys_profile B/bench/tethys_profile
                            [--case LINKS MODES EVALS [REEL ENVIRONMENT]]... [--reps 15]
"""
import argparse
import statistics
import subprocess
import time


def timed(driver, case, outputs):
    start = time.perf_counter()
    out = subprocess.run([driver, *map(str, case)], check=True, stdout=subprocess.PIPE, text=True)
    elapsed = time.perf_counter() - start
    outputs.add(out.stdout.strip())
    return elapsed


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--case", nargs="+", type=int, action="append",
                   help="LINKS MODES EVALS [REEL ENVIRONMENT]: the driver's arguments")
    p.add_argument("--reps", type=int, default=15)
    args = p.parse_args()
    cases = args.case or [[11, 3, 200000], [101, 1, 40000], [1001, 1, 3000]]
    for case in cases:
        if len(case) not in (3, 5):
            p.error("--case takes LINKS MODES EVALS [REEL ENVIRONMENT]")
    print("| links | modes | environment | A median [s] | B median [s] | "
          "B / A, median of pairs (quartiles) |")
    print("| --- | --- | --- | --- | --- | --- |")
    checksums = []
    for case in cases:
        a, b = [], []
        out_a, out_b = set(), set()
        for rep in range(args.reps):
            order = ((a, args.a, out_a), (b, args.b, out_b))
            for times, driver, outs in order if rep % 2 == 0 else order[::-1]:
                times.append(timed(driver, case, outs))
        checksums.append((case, out_a, out_b))
        ratios = [y / x for x, y in zip(a, b)]
        q = statistics.quantiles(ratios, n=4)
        level = case[4] if len(case) == 5 else 0
        print(f"| {case[0]} | {case[1]} | {level} | {statistics.median(a):.4f} | "
              f"{statistics.median(b):.4f} | {statistics.median(ratios):.4f} ({q[0]:.4f} to "
              f"{q[2]:.4f}) |")
    print()
    for case, out_a, out_b in checksums:
        same = "the same" if out_a == out_b else "different"
        print(f"{' '.join(map(str, case))}: A printed {sorted(out_a)}, B {sorted(out_b)} "
              f"({same})")


if __name__ == "__main__":
    main()
