#!/usr/bin/python3
"""No include runs back up (docs/architecture.md): every quoted include of a file in src/ names a
file of its own layer or of a layer below it. A public header (include/tethys/) counts as the
layer that implements it (tethys/invariants.hpp is the outputs'); the headers of data types
and leaves (specs, the Model, types, errors, limits, profiles, orbits, the environment's specs)
are below every layer. Prints each include that runs up, with file:line, and exits 1 if any.

Usage: scripts/check_layers.py [ROOT]   (ROOT: the repository, default this script's parent)
"""
import os
import re
import sys

# From the bottom up: a layer may include its own and the ones before it.
LAYERS = ["profile", "compile", "mechanics", "environment", "chain", "outputs", "integrate",
          "analysis", "scenario", "run"]
# The public headers whose functions a layer implements; the others are data and leaves.
PUBLIC = {
    "tethys/dynamics.hpp": "chain",
    "tethys/invariants.hpp": "outputs",
    "tethys/outputs.hpp": "outputs",
    "tethys/geometry.hpp": "outputs",
    "tethys/simulate.hpp": "integrate",
    "tethys/modes.hpp": "analysis",
    "tethys/time_scales.hpp": "analysis",
    "tethys/scenario.hpp": "scenario",
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def layer_of_include(name):
    if name in PUBLIC:
        return PUBLIC[name]
    if name.startswith("tethys/"):
        return None  # data and leaves: below every layer
    top = name.split("/", 1)[0]
    return top if top in LAYERS else None


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(
        os.path.abspath(__file__)))
    src = os.path.join(root, "src")
    problems, count = [], 0
    for here, _, files in sorted(os.walk(src)):
        rel = os.path.relpath(here, src)
        own = rel.split(os.sep, 1)[0]
        if own not in LAYERS:
            continue  # (src/version.cpp)
        for name in sorted(files):
            if not name.endswith((".cpp", ".hpp")):
                continue
            path = os.path.join(here, name)
            text = open(path, encoding="utf-8").read()
            for m in INCLUDE.finditer(text):
                count += 1
                target = layer_of_include(m.group(1))
                if target is not None and LAYERS.index(target) > LAYERS.index(own):
                    line = text.count("\n", 0, m.start()) + 1
                    problems.append(f"{os.path.relpath(path, root)}:{line}: {own}/ includes "
                                    f"{m.group(1)} of {target}/, a layer above it")
    for p in problems:
        print(p, file=sys.stderr)
    print(f"check_layers: {count} includes in src/; {len(problems)} run back up")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
