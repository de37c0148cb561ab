#!/usr/bin/python3
"""What a few headers and templates cost a translation unit to compile (docs/performance.md 6):
one-line units, each compiled alone with g++ in Release (-O2) and with the sanitizer pass's
flags (-O1 -g1 -fsanitize=address,undefined); CPU seconds of the compiler, median of REPS runs.

Usage: scripts/unit_costs.py [--reps 3] [--cxx g++]   (from the repository's root)
"""
import argparse
import os
import resource
import statistics
import subprocess
import tempfile

EIGEN = "/usr/include/eigen3"
UNITS = {
    "an empty test: GoogleTest, Eigen and tethys's public headers": """
#include <gtest/gtest.h>
#include <Eigen/Dense>
#include "tethys/dynamics.hpp"
#include "tethys/simulate.hpp"
TEST(A, B) { EXPECT_EQ(1, 1); }
""",
    "Eigen::EigenSolver<MatrixXd>": """
#include <Eigen/Eigenvalues>
Eigen::VectorXcd f(const Eigen::MatrixXd& a) { return Eigen::EigenSolver<Eigen::MatrixXd>(a).eigenvalues(); }
""",
    "Eigen::SelfAdjointEigenSolver<MatrixXd>": """
#include <Eigen/Eigenvalues>
Eigen::VectorXd f(const Eigen::MatrixXd& a) { return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues(); }
""",
    "Eigen::BDCSVD<MatrixXd>, V": """
#include <Eigen/SVD>
Eigen::MatrixXd f(const Eigen::MatrixXd& a) { return Eigen::BDCSVD<Eigen::MatrixXd>(a, Eigen::ComputeFullV).matrixV(); }
""",
    "Eigen::JacobiSVD<MatrixXd>, V": """
#include <Eigen/SVD>
Eigen::MatrixXd f(const Eigen::MatrixXd& a) { return Eigen::JacobiSVD<Eigen::MatrixXd>(a, Eigen::ComputeFullV).matrixV(); }
""",
    "std::regex_replace": """
#include <regex>
#include <string>
std::string f(const std::string& t) { return std::regex_replace(t, std::regex("\\\\s+"), " "); }
""",
}
FLAGS = {
    "Release": ["-O2", "-DNDEBUG"],
    "sanitizers": ["-O1", "-g1", "-fsanitize=address,undefined", "-fno-omit-frame-pointer"],
}


def compile_seconds(cxx, source, flags, work):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([cxx, "-std=c++20", *flags, "-Iinclude", "-Isrc", "-I" + EIGEN, "-c", source,
                    "-o", os.path.join(work, "unit.o")], check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--reps", type=int, default=3)
    p.add_argument("--cxx", default="g++")
    args = p.parse_args()
    print("| unit | " + " | ".join(f"{k}, CPU s" for k in FLAGS) + " |")
    print("| --- |" + " --- |" * len(FLAGS))
    with tempfile.TemporaryDirectory() as work:
        for name, text in UNITS.items():
            source = os.path.join(work, "unit.cpp")
            with open(source, "w") as f:
                f.write(text)
            cells = []
            for flags in FLAGS.values():
                times = [compile_seconds(args.cxx, source, flags, work) for _ in range(args.reps)]
                cells.append(f"{statistics.median(times):.1f}")
            print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
