#!/usr/bin/env python3
"""Behaviour snapshot of a build, for refactors that must not change behaviour.

    python3 tests/tools/snapshot.py BUILD/src/tractionlab OUTDIR      # take a snapshot
    diff -r OUTDIR_BEFORE OUTDIR_AFTER                                 # compare two

It records, for every scenario under scenarios/:
  series/<name>/timeseries.csv, summary.json, stdout, rc   (`run`, byte for byte)
  series/<name>.compare/ (`compare --no-plots`: on/, off/, comparison.json and .md)
and errors.txt: the exit status and the full output of `check` on thousands of
mutated inputs (every leaf key of every scenario set to wrong values through
--set, an unknown sibling key, the key's line deleted from the file), so that a
change to the loader that alters any message word or any accepted value shows.
Only the standard library: runs where the project runs.
"""
import os
import re
import subprocess
import sys
import tempfile

BAD_VALUES = ["abc", "-1", "0", "1e9", "0.5", "[1, 2]", "{a: 1}", "true", "''", "2"]
LEAF = re.compile(r"^(\s*)([A-Za-z_][A-Za-z_0-9]*):\s*(.*?)\s*(#.*)?$")


def leaves(text):
    """(path, line index, is_leaf) of every block-style key, from indentation."""
    stack = []  # (indent, key)
    out = []
    for i, line in enumerate(text.splitlines()):
        if not line.strip() or line.lstrip().startswith("#") or line.lstrip().startswith("-"):
            continue
        m = LEAF.match(line)
        if not m:
            continue
        ind, key, val = len(m.group(1)), m.group(2), m.group(3)
        while stack and stack[-1][0] >= ind:
            stack.pop()
        path = ".".join([k for _, k in stack] + [key])
        out.append((path, i, bool(val)))
        stack.append((ind, key))
    return out


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    tl, out = os.path.abspath(sys.argv[1]), sys.argv[2]
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    scen = []
    for d, _, fs in os.walk(os.path.join(root, "scenarios")):
        if "/scenarios/presets" in d + "/":
            continue
        scen += [os.path.join(d, f) for f in fs if f.endswith(".yaml")]
    scen.sort()
    os.makedirs(os.path.join(out, "series"), exist_ok=True)
    errors = []
    with tempfile.TemporaryDirectory() as tmp:
        for f in scen:
            rel = os.path.relpath(f, os.path.join(root, "scenarios"))[:-5].replace("/", "__")
            d = os.path.join(out, "series", rel)
            rc, text = run([tl, "run", f, "--out", d, "--quiet"])
            with open(os.path.join(d + ".stdout"), "w") as fh:
                fh.write(f"rc {rc}\n{text}")
            rc, text = run([tl, "compare", f, "--out", d + ".compare", "--quiet", "--no-plots"])
            with open(os.path.join(d + ".compare.stdout"), "w") as fh:
                fh.write(f"rc {rc}\n{text}")
            src = open(f).read()
            lines = src.splitlines()
            for path, i, is_leaf in leaves(src):
                sets = [f"{path}={v}" for v in BAD_VALUES] if is_leaf else []
                sets.append(f"{path}.zzz=1" if not is_leaf else f"{path.rsplit('.', 1)[0]}.zzz=1" if "." in path else "zzz=1")
                for s in sets:
                    rc, text = run([tl, "check", f, "--set", s])
                    errors.append(f"== {rel} --set {s}\nrc {rc}\n{text}")
                mutated = os.path.join(tmp, os.path.basename(f))
                with open(mutated, "w") as fh:
                    fh.write("\n".join(lines[:i] + lines[i + 1:]) + "\n")
                rc, text = run([tl, "check", mutated])
                errors.append(f"== {rel} delete line {i + 1} ({path})\nrc {rc}\n{text}")
    with open(os.path.join(out, "errors.txt"), "w") as fh:
        fh.write("\n".join(errors))
    print(f"{len(scen)} scenarios, {len(errors)} mutated inputs -> {out}")


if __name__ == "__main__":
    main()
