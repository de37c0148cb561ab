"""Every snippet of README.md and docs/*.md runs as written: each ```python block as a script,
each command line of a ```sh block that runs tethys, and each ```yaml block as a scenario (a
whole one, a top-level section spliced into the documented Fig. 5 scenario, or a tether's keys
spliced into its tether), in one scratch directory that has the repository's scenarios, the
examples and the build tree where the snippets expect them. The files are taken in order,
README first, so that a snippet reading the output of an earlier one finds it."""
import copy
import os
import re
import subprocess
import sys
import textwrap

import pytest
import yaml

import tethys
from conftest import BUILD_DIR, SOURCE_DIR

DOCUMENTS = ["README.md"] + sorted(
    str(p.relative_to(SOURCE_DIR)) for p in (SOURCE_DIR / "docs").glob("*.md"))
FENCE = re.compile(r"^```(\w+)\n(.*?)^```", re.M | re.S)
# Lines of sh blocks that are not examples to run here: the README's two commands for a new
# machine (they install, build and test the whole tree: what CI runs).
NOT_RUN = ("make ",)
SCENARIO_KEYS = {"name", "description", "orbit", "environment", "links", "simulation", "initial",
                 "events"}
TETHER_KEYS = {"ea_n", "density_kg_per_m", "damping", "tension_only", "model", "beads", "modes",
               "length", "reel", "drag", "current"}


def snippets():
    for doc in DOCUMENTS:
        text = (SOURCE_DIR / doc).read_text()
        for i, m in enumerate(FENCE.finditer(text)):
            line = text[: m.start()].count("\n") + 1
            yield pytest.param(doc, m.group(1), m.group(2), id=f"{doc}:{line}:{m.group(1)}")


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    w = tmp_path_factory.mktemp("docs")
    for name, target in (("scenarios", SOURCE_DIR / "scenarios"),
                         ("python", SOURCE_DIR / "python"), ("build", BUILD_DIR)):
        (w / name).symlink_to(target)
    return w


def commands(block: str):
    """The command lines of a sh block (continuations joined), those that run tethys."""
    joined = block.replace("\\\n", " ")
    for line in joined.splitlines():
        line = line.strip()
        if not line or line.startswith("#") or line.startswith(NOT_RUN):
            continue
        if line.startswith("tethys "):  # (a placeholder for the built program)
            line = "build/" + line
        yield line


def base_scenario():
    """The scenario file docs/scenario.md documents (Fig. 5's), as data."""
    with open(SOURCE_DIR / "scenarios" / "stss-3body-stationkeeping.yaml") as f:
        return yaml.safe_load(f)


def run(args, workdir, **kw):
    env = dict(os.environ, PYTHONPATH=str(BUILD_DIR / "python"))
    done = subprocess.run(args, cwd=workdir, env=env, capture_output=True, text=True,
                          timeout=600, **kw)
    assert done.returncode == 0, f"{args}\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}"
    return done


@pytest.mark.parametrize("doc, language, block", snippets())
def test_snippet_runs_as_written(doc, language, block, workdir):
    if language == "python":
        script = workdir / "snippet.py"
        script.write_text(block)
        run([sys.executable, str(script)], workdir)
    elif language == "sh":
        ran = 0
        for line in commands(block):
            # (the documentation's own text, run by bash as a reader would paste it)
            run(["bash", "-c", line], workdir)
            ran += 1
        assert ran or all(l.strip().startswith(NOT_RUN + ("#",)) or not l.strip()
                          for l in block.splitlines())
    elif language == "yaml":
        data = yaml.safe_load(textwrap.dedent(block))
        assert isinstance(data, dict), block
        if {"orbit", "links"} <= set(data):
            spec = data
            (workdir / "scenario.yaml").write_text(block)  # (what the sh examples run)
        elif set(data) <= SCENARIO_KEYS:
            spec = dict(base_scenario(), **data)
        elif set(data) <= TETHER_KEYS:
            spec = base_scenario()
            if data.get("model") == "beads":  # (no modes, and no modal initial values)
                spec["links"][1]["tether"].pop("modes", None)
                spec["links"][1].pop("initial", None)
            spec["links"][1]["tether"].update(copy.deepcopy(data))
        elif set(data) == {"rigid"}:  # a body: the scenario's tip body
            spec = base_scenario()
            spec["links"][2]["rigid"] = copy.deepcopy(data["rigid"])
        else:
            pytest.fail(f"a yaml snippet of no known section: {sorted(data)}")
        tethys.from_dict(spec, source=doc).compile()
    elif language in ("cpp", "cmake"):
        pytest.skip("C++ and CMake snippets: examples/embed builds the same calls (install test)")
    else:
        pytest.fail(f"a snippet in {language!r}: teach test_docs.py to run it")
