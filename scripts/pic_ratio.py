#!/usr/bin/python3
"""The cost of a position-independent library: paired runs of two builds of the profiling driver.

Times `tethys_profile LINKS MODES EVALS` of build A and of build B back to back, REPS times (the
order alternating), and prints each one's median and the median over the pairs of B's time over
A's (docs/performance.md, "Compile time"). Made for A = the library as an executable's code
(-fPIE, the compiler's default) and B = position-independent (-fPIC -fno-semantic-interposition),
which the program, the tests and the Python module share.

Usage: scripts/pic_ratio.py A/bench/tethys_profile B/bench/tethys_profile
                            [--case LINKS MODES EVALS]... [--reps 15]
"""
import argparse
import statistics
import subprocess
import time


def timed(driver, case):
    start = time.perf_counter()
    subprocess.run([driver, *map(str, case)], check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--case", nargs=3, type=int, action="append",
                   metavar=("LINKS", "MODES", "EVALS"))
    p.add_argument("--reps", type=int, default=15)
    args = p.parse_args()
    cases = args.case or [[11, 3, 200000], [101, 1, 40000], [1001, 1, 3000]]
    print("| links | modes | A median [s] | B median [s] | B / A, median of pairs (quartiles) |")
    print("| --- | --- | --- | --- | --- |")
    for case in cases:
        a, b = [], []
        for rep in range(args.reps):
            for which in ((a, args.a), (b, args.b)) if rep % 2 == 0 else ((b, args.b), (a, args.a)):
                which[0].append(timed(which[1], case))
        ratios = [y / x for x, y in zip(a, b)]
        q = statistics.quantiles(ratios, n=4)
        print(f"| {case[0]} | {case[1]} | {statistics.median(a):.4f} | {statistics.median(b):.4f} "
              f"| {statistics.median(ratios):.4f} ({q[0]:.4f} to {q[2]:.4f}) |")


if __name__ == "__main__":
    main()
