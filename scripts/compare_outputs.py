#!/usr/bin/env python3
"""Runs every rocklab subcommand on the shipped data_synthetic configs with two builds and
compares what they write, file by file: byte for byte, except the run's own clock (the wall and
generation times in summary.json, JSON lines and CSV columns, HDF5 wall_time datasets) and HDF5
object times (HDF5 files are compared as data and attributes). A refactor that must not change
results passes when every file matches.

Usage: scripts/compare_outputs.py OLD_ROCKLAB NEW_ROCKLAB [--out DIR] [--quick]
(--quick leaves out the runs over a minute: the DEM rock specimens and the calibration.)"""
import argparse
import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "data_synthetic"
# summary.json keys that hold the run's own clock or machine, not a result.
VOLATILE = {"wall_time_s", "generation_time_s", "cpu_time_s", "wall_time"}


def runs(quick):
    """(name, [args...]) in order; {out} is the run's own output folder, {prev} the folder of
    the run before it."""
    out = []
    for case in ("cylinder", "disc", "scope", "shaped"):
        out.append((f"synth-shpb-{case}", ["synth", "shpb", DATA / f"shpb/{case}/synth.toml"]))
        out.append((f"shpb-{case}", ["shpb", "reduce", "{prev}/shpb.toml"]))
    for case in ("uct", "bdt"):
        out.append((f"synth-static-{case}", ["synth", "static", DATA / f"static/{case}/synth.toml"]))
        out.append((f"static-{case}", ["static", case, "{prev}/static.toml"]))
    for case in ("strain", "disc"):
        out.append((f"synth-speckle-{case}", ["synth", "speckle", DATA / f"dic/{case}/synth.toml"]))
        out.append((f"dic-{case}", ["dic", "track", "{prev}/dic.toml"]))
    for case in ("cylinder", "disc"):
        base = DATA / f"experiment/{case}"
        out.append((f"experiment-{case}", ["experiment", base / "virtual/experiment.toml"]))
        out.append((f"synth-experiment-{case}", ["synth", "experiment", base / "synth.toml"]))
    for case in ("uct", "bdt", "bdt_grains", "bdt_random", "shpb_uct", "shpb_bdt"):
        out.append((f"dem-{case}", ["dem", "run", DATA / f"dem/{case}/scene.toml"]))
    out.append(("dem-shpb_bdt-reduced", ["shpb", "reduce", "{prev}/shpb.toml"]))
    out.append(("dem-grains", ["dem", "grains", DATA / "dem/bdt_grains/scene.toml"]))
    out.append(("dem-study-uct", ["dem", "study", DATA / "dem/uct/scene.toml", "-n", "3"]))
    if not quick:
        for case in ("uct", "bdt"):
            out.append((f"dem-rock-{case}", ["dem", "run", DATA / f"dem/rock/{case}.toml"]))
        out.append(("calibrate-bdt", ["calibrate", DATA / "calibrate/bdt/calibrate.toml"]))
    return out


def run_all(exe, top, quick):
    top.mkdir(parents=True)
    prev = None
    for name, args in runs(quick):
        folder = top / name
        argv = [str(exe), "--quiet", "--force"]
        argv += [str(a).replace("{prev}", str(prev)) for a in args] + ["--out", str(folder)]
        done = subprocess.run(argv, capture_output=True, text=True)
        (top / f"{name}.exit").write_text(f"{done.returncode}\n{done.stderr}")
        prev = folder


ROUND_OFF = 1e-13  # relative: numbers this close count as round-off (see close())


def close(a, b):
    """Whether two numbers differ by round-off alone (ROUND_OFF relative): what moving an
    expression into another function can do where the compiler fuses a * b + c into one FMA
    (GCC contracts by default with -march=x86-64-v3; t0 + dt * i then differs in its last bits,
    more of them where t0 and dt * i cancel), not a change of the computation."""
    if a == b or (a != a and b != b):
        return True
    return abs(a - b) <= ROUND_OFF * max(abs(a), abs(b))


def match(x, y):
    if isinstance(x, dict) and isinstance(y, dict):
        return x.keys() == y.keys() and all(match(x[k], y[k]) for k in x)
    if isinstance(x, list) and isinstance(y, list):
        return len(x) == len(y) and all(match(u, v) for u, v in zip(x, y))
    if isinstance(x, float) or isinstance(y, float):
        return isinstance(x, (int, float)) and isinstance(y, (int, float)) and close(float(x), float(y))
    return x == y


def number(text):
    try:
        return float(text)
    except ValueError:
        return text


def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in VOLATILE}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def csv_rows(text):
    """The rows of a CSV without its volatile columns (the header names them)."""
    lines = text.decode().splitlines()
    if not lines:
        return []
    header = lines[0].split(",")
    keep = [k for k, name in enumerate(header) if name not in VOLATILE]
    return [[row[k] for k in keep if k < len(row)] for row in (l.split(",") for l in lines)]


def h5_content(path):
    import h5py
    import numpy as np

    items = {}

    def visit(name, obj):
        if name.split("/")[-1] in VOLATILE:
            return
        attrs = {k: np.asarray(v).tobytes() for k, v in obj.attrs.items()}
        data = obj[()].tobytes() if isinstance(obj, h5py.Dataset) else None
        items[name] = (attrs, data)

    with h5py.File(path, "r") as f:
        f.visititems(visit)
        items["/"] = ({k: np.asarray(v).tobytes() for k, v in f.attrs.items()}, None)
    return items


def same(a, b, old_top, new_top):
    """'exact', 'round-off' (numbers within ROUND_OFF) or ''."""
    if a.suffix == ".h5":
        return "exact" if h5_content(a) == h5_content(b) else ""
    x, y = a.read_bytes(), b.read_bytes()
    # Paths the runs write into their outputs name their own tree.
    x = x.replace(str(old_top).encode(), str(new_top).encode())
    if a.suffix == ".exit":
        return "exact" if x.split(b"\n")[0] == y.split(b"\n")[0] else ""
    if a.suffix == ".json":
        u, v = strip(json.loads(x)), strip(json.loads(y))
    elif a.suffix == ".jsonl":
        u = [strip(json.loads(line)) for line in x.splitlines() if line.strip()]
        v = [strip(json.loads(line)) for line in y.splitlines() if line.strip()]
    elif a.suffix == ".csv":
        u, v = csv_rows(x), csv_rows(y)
        if u == v:
            return "exact"
        u = [[number(c) for c in row] for row in u]
        v = [[number(c) for c in row] for row in v]
    else:
        return "exact" if x == y else ""
    return "exact" if u == v else "round-off" if match(u, v) else ""


def compare(old_top, new_top):
    old = {p.relative_to(old_top) for p in old_top.rglob("*") if p.is_file()}
    new = {p.relative_to(new_top) for p in new_top.rglob("*") if p.is_file()}
    problems = [f"only in the old build's outputs: {p}" for p in sorted(old - new)]
    problems += [f"only in the new build's outputs: {p}" for p in sorted(new - old)]
    rounded = []
    for p in sorted(old & new):
        verdict = same(old_top / p, new_top / p, old_top, new_top)
        if not verdict:
            problems.append(f"differs: {p}")
        elif verdict == "round-off":
            rounded.append(p)
    return len(old & new), problems, rounded


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--out", default="/tmp/rocklab-compare")
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    top = Path(a.out)
    shutil.rmtree(top, ignore_errors=True)
    for exe, side in ((a.old, "old"), (a.new, "new")):
        run_all(Path(exe).resolve(), top / side, a.quick)
    count, problems, rounded = compare(top / "old", top / "new")
    for p in problems:
        print(p)
    for p in rounded:
        print(f"equal to round-off ({ROUND_OFF:g} relative), not bit for bit: {p}")
    exits = sorted((top / "new").glob("*.exit"))
    failed = [e.stem for e in exits if not e.read_text().startswith("0\n")]
    if failed:
        print("runs that did not exit 0 (in both builds):", ", ".join(failed))
    print(f"{count} files compared over {len(exits)} runs: {count - len(problems) - len(rounded)} "
          f"identical, {len(rounded)} equal to round-off, {len(problems)} differ")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
