#!/usr/bin/python3
"""Every equation of docs/theory.md that the code or a document cites exists: each "T n" (with its
letter, "T 14a"; ranges "T 53-T 55" and "T 14a-b" cite both ends) in the sources, tests, scripts,
Python package, viewer and documents must be a label "(T n)" written in docs/theory.md. Prints what is cited and
not defined, with file:line, and exits 1 if anything is.

Usage: scripts/check_theory_refs.py [ROOT]   (ROOT: the repository, default this script's parent)
"""
import os
import re
import sys

# Where the theory is cited.
FOLDERS = ["apps", "bench", "docs", "examples", "fuzz", "include", "python", "scenarios",
           "scripts", "src", "tests", "viewer/src"]
TOP_FILES = ["README.md", "CONTRIBUTING.md", "CHANGELOG.md"]
SUFFIXES = (".cpp", ".hpp", ".h", ".py", ".js", ".mjs", ".cmake", ".txt", ".sh", ".md", ".yaml")

# A label in theory.md: "(T 14a)" (one or more on a line, as equation tags).
LABEL = re.compile(r"\(T (\d+[a-z]?)\)")
# A citation: "T 12", "T 14a", "T 14a-b", "T 53-T 55", "T 53-55". "T" stands alone (not "DT 1")
# and is followed by one space and the number.
CITATION = re.compile(r"(?<![A-Za-z0-9_])T (\d+)([a-z]?)(?:-(?:T )?(\d+)?([a-z])?)?(?![0-9])")


def labels(theory_path):
    defined = set()
    with open(theory_path, encoding="utf-8") as f:
        for line in f:
            defined.update(LABEL.findall(line))
    return defined


def cited_in(text):
    """Yield (label, offset) for each equation a text cites."""
    for m in CITATION.finditer(text):
        number, letter, end_number, end_letter = m.groups()
        yield number + letter, m.start()
        if end_number:
            yield end_number + (end_letter or ""), m.start()
        elif end_letter:  # "T 14a-b": the same number, the other letter
            yield number + end_letter, m.start()


def citing_files(root):
    for name in TOP_FILES:
        if os.path.isfile(os.path.join(root, name)):
            yield os.path.join(root, name)
    for folder in FOLDERS:
        top = os.path.join(root, folder)
        for here, dirs, files in os.walk(top):
            dirs[:] = sorted(d for d in dirs if d not in ("node_modules", "__pycache__"))
            for name in sorted(files):
                if name.endswith(SUFFIXES):
                    yield os.path.join(here, name)


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(
        os.path.abspath(__file__)))
    defined = labels(os.path.join(root, "docs", "theory.md"))
    if not defined:
        print("check_theory_refs: no (T n) label in docs/theory.md", file=sys.stderr)
        return 1
    missing, count = [], 0
    for path in citing_files(root):
        if os.path.abspath(path) == os.path.abspath(__file__):
            continue  # this file's own examples
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
        for label, offset in cited_in(text):
            count += 1
            if label not in defined:
                line = text.count("\n", 0, offset) + 1
                missing.append(f"{os.path.relpath(path, root)}:{line}: T {label} is not a "
                               "label of docs/theory.md")
    for m in missing:
        print(m, file=sys.stderr)
    print(f"check_theory_refs: {count} citations of {len(defined)} labels; "
          f"{len(missing)} undefined")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
