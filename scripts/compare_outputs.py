#!/usr/bin/env python3
"""Runs every rocklab subcommand on the shipped data_synthetic configs with two builds and
compares what they write, file by file: byte for byte, except the run's own clock (the wall and
generation times in summary.json, JSON lines and CSV columns, HDF5 wall_time datasets) and HDF5
object times (HDF5 files are compared as data and attributes). A refactor that must not change
results passes when every file matches.

The changes made on purpose since the refactors began (INTENDED, each with its reason) are
applied to the old build's outputs before comparing, and each one met is reported: CSV columns
of codes that now name their choice, config files written from the typed schema (compared as
TOML values, not text), the summary's config echo of keys the schema gained and of the striker
defaults that a scene not of kind shpb echoes but never uses. Build both sides with
-DCMAKE_CXX_FLAGS=-ffp-contract=off to compare the computations without the compiler's freedom
to fuse a * b + c (where inlining moves, the fused and unfused results differ in the last bits).

Usage: scripts/compare_outputs.py OLD_ROCKLAB NEW_ROCKLAB [--out DIR] [--quick]
(--quick leaves out the runs over a minute: the DEM rock specimens and the calibration.)"""
import argparse
import json
import math
import shutil
import subprocess
import sys
import tomllib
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


# Columns that held a code and now hold the choice's name: old name -> (new name, codes).
RENAMED_COLUMNS = {
    "mode_1tension_2shear": ("mode", {"1": "tension", "2": "shear"}),
    "crack_start_1contact_2between_3centre":
        ("crack_start", {"nan": "none", "1": "contact", "2": "between", "3": "centre"}),
    "stage_0design_1surrogate_2local_3global":
        ("stage", {"0": "design", "1": "surrogate", "2": "local", "3": "global"}),
}
# The striker's keys a scene echoes in summary.json: one model with the virtual bar's defaults
# (shpb/striker.hpp); a scene not of kind shpb echoes them but has no striker.
STRIKER_ECHO = "striker"
INTENDED = {
    "columns": "CSV columns of codes now name their choice (cracks.csv mode, realisations.csv "
               "crack_start, history.csv stage)",
    "toml": "config files written from the typed schema (ConfigToToml): the same TOML values, "
            "written as the schema orders and formats them, some defaults shown",
    "echo keys": "the config echo holds keys the schema gained (the bars' shpb keys, the "
                 "striker's tail)",
    "striker": "the striker's defaults are the virtual bar's (one striker model), echoed by "
               "scenes that have no striker",
    "vtu": "VTK files written binary (zlib-compressed, appended) instead of ASCII: the same "
           "arrays to the ASCII file's digits",
    "new files": "the DEM's bonds and cracks as VTK too (bonds.pvd, vtk/bonds_STEP.vtu, "
                 "cracks.vtu)",
}
NEW_FILES = ("bonds.pvd", "cracks.vtu", "bonds_")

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


def csv_rows(text, met=None):
    """The rows of a CSV without its volatile columns (the header names them); with `met`, the
    renamed code columns as they are now written (and "columns" added to met)."""
    lines = text.decode().splitlines()
    if not lines:
        return []
    rows = [line.split(",") for line in lines]
    if met is not None:
        for k, name in enumerate(rows[0]):
            if name in RENAMED_COLUMNS:
                new_name, codes = RENAMED_COLUMNS[name]
                rows[0][k] = new_name
                for row in rows[1:]:
                    row[k] = codes.get(row[k], row[k])
                met.add("columns")
    keep = [k for k, name in enumerate(rows[0]) if name not in VOLATILE]
    return [[row[k] for k in keep if k < len(row)] for row in rows]


def vtu_arrays(data):
    """Each DataArray of a .vtu file by name, as floats: ASCII text, or appended binary blocks
    in VTK's zlib layout (UInt64 headers)."""
    import re
    import struct
    import zlib

    text = data.decode("latin-1")
    types = {"Float64": "d", "Float32": "f", "Int32": "i", "Int64": "q", "UInt8": "B"}
    start = text.find('<AppendedData encoding="raw">')
    blob = data[text.find("_", start) + 1:] if start >= 0 else b""
    out = {}
    for m in re.finditer(r'<DataArray type="(\w+)" Name="(\w+)"[^>]*?(/?)>', text):
        kind, name = m.group(1), m.group(2)
        if m.group(3) != "/":  # ASCII: the values up to </DataArray>
            body = text[m.end():text.find("</DataArray>", m.end())]
            out[name] = [float(v) for v in body.split()]
            continue
        at = int(re.search(r'offset="(\d+)"', m.group(0)).group(1))
        blocks, size, last = struct.unpack_from("<3Q", blob, at)
        packed = struct.unpack_from(f"<{blocks}Q", blob, at + 24)
        raw, pos = b"", at + 24 + 8 * blocks
        for c in packed:
            raw += zlib.decompress(blob[pos:pos + c])
            pos += c
        code = types[kind]
        out[name] = [float(v) for v in struct.unpack(f"<{len(raw) // struct.calcsize(code)}{code}", raw)]
    return out


def same_vtu(x, y):
    """The arrays of two .vtu files equal to the ASCII writer's digits (6 of them for damage:
    5e-6 relative)."""
    u, v = vtu_arrays(x), vtu_arrays(y)
    if u.keys() != v.keys():
        return False
    return all(len(u[k]) == len(v[k]) and
               all(abs(a - b) <= 1e-5 * max(abs(a), abs(b)) for a, b in zip(u[k], v[k]))
               for k in u)


def shown_keys(old, new):
    """The old TOML table with the keys the new one shows that the old left at their defaults
    (the run that reads each file echoes its effective config: compared as well)."""
    out = dict(old)
    for k, v in new.items():
        if k not in out:
            out[k] = v
        elif isinstance(out[k], dict) and isinstance(v, dict):
            out[k] = shown_keys(out[k], v)
    return out


def intended_echo(old, new, met):
    """The old summary's config echo with the keys the new schema gained and, for a scene that
    is not of kind shpb, the new striker defaults."""
    if not (isinstance(old, dict) and isinstance(new, dict)):
        return old
    out = dict(old)
    oc, nc = old.get("config"), new.get("config")
    if not (isinstance(oc, dict) and isinstance(nc, dict)):
        return out
    oc = json.loads(json.dumps(oc))

    def gain(o, n):
        for k, v in n.items():
            if k not in o:
                o[k] = v
                met.add("echo keys")
            elif isinstance(o[k], dict) and isinstance(v, dict):
                gain(o[k], v)

    scene = oc.get("scene", {})
    if isinstance(scene, dict) and scene.get("kind") not in (None, "shpb") and STRIKER_ECHO in nc:
        if oc.get(STRIKER_ECHO) != nc[STRIKER_ECHO]:
            oc[STRIKER_ECHO] = nc[STRIKER_ECHO]
            met.add("striker")
    gain(oc, nc)
    out["config"] = oc
    return out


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


def same(a, b, old_top, new_top, met):
    """'exact', 'round-off' (numbers within ROUND_OFF) or ''; the INTENDED changes met go into
    `met`."""
    if a.suffix == ".h5":
        return "exact" if h5_content(a) == h5_content(b) else ""
    x, y = a.read_bytes(), b.read_bytes()
    # Paths the runs write into their outputs name their own tree.
    x = x.replace(str(old_top).encode(), str(new_top).encode())
    if a.suffix == ".exit":
        return "exact" if x.split(b"\n")[0] == y.split(b"\n")[0] else ""
    if x == y:
        return "exact"
    if a.suffix == ".json":
        v = strip(json.loads(y))
        u = intended_echo(strip(json.loads(x)), v, met)
    elif a.suffix == ".jsonl":
        u = [strip(json.loads(line)) for line in x.splitlines() if line.strip()]
        v = [strip(json.loads(line)) for line in y.splitlines() if line.strip()]
    elif a.suffix == ".csv":
        u, v = csv_rows(x, met), csv_rows(y)
        if u == v:
            return "exact"
        u = [[number(c) for c in row] for row in u]
        v = [[number(c) for c in row] for row in v]
    elif a.suffix == ".vtu":
        if same_vtu(x, y):
            met.add("vtu")
            return "exact"
        return ""
    elif a.suffix == ".toml":
        u, v = tomllib.loads(x.decode()), tomllib.loads(y.decode())
        u = shown_keys(u, v)
        if u == v:
            met.add("toml")
    else:
        return ""
    return "exact" if u == v else "round-off" if match(u, v) else ""


def compare(old_top, new_top):
    old = {p.relative_to(old_top) for p in old_top.rglob("*") if p.is_file()}
    new = {p.relative_to(new_top) for p in new_top.rglob("*") if p.is_file()}
    problems = [f"only in the old build's outputs: {p}" for p in sorted(old - new)]
    added = sorted(p for p in new - old if any(p.name.startswith(f) for f in NEW_FILES))
    problems += [f"only in the new build's outputs: {p}" for p in sorted(new - old)
                 if p not in added]
    rounded, met = [], {"new files": added} if added else {}
    for p in sorted(old & new):
        changes = set()
        verdict = same(old_top / p, new_top / p, old_top, new_top, changes)
        if not verdict:
            problems.append(f"differs: {p}")
            continue
        if verdict == "round-off":
            rounded.append(p)
        for c in changes:
            met.setdefault(c, []).append(p)
    return len(old & new), problems, rounded, met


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
    count, problems, rounded, met = compare(top / "old", top / "new")
    for p in problems:
        print(p)
    for change, files in met.items():
        print(f"changed as intended ({INTENDED[change]}): {len(files)} files, e.g. {files[0]}")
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
