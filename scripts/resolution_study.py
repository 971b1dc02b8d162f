#!/usr/bin/env python3
"""The resolution study of docs/dem.md: how the strengths each bond law gives change with the
particle size at fixed micro-parameters, on the rock scenes (data_synthetic/dem/rock/uct.toml and
bdt.toml, the flat joint) and the same scenes with the parallel bond.

"Fixed micro-parameters" are the ones that do not name a size: the bonds' strengths (Pa) and
the moduli behind the stiffnesses. A bond's stiffness per area (Pa/m) over a pair of length
about 2 R gives a modulus k 2 R, so it goes as 1 / R; a contact's stiffness (N/m) over a contact
area of order R^2 and a length of order R goes as R. With the radius scaled by s, the script
scales bond.normal_stiffness and bond.shear_stiffness by 1 / s and contact.normal_stiffness by s,
so the specimen's modulus stays put and only the strengths can move. The disc closes at 5 /s
(2.5 /s in bdt.toml: 5 % higher, the same at every size, a third cheaper).

Usage: scripts/resolution_study.py [BUILD_DIR] [--seeds N] [--laws flat_joint,parallel] [--out FILE]
Runs on the Python package of BUILD_DIR (rocklab.dem.run, one scene dict a run) and writes
FILE (docs/bench/resolution_study.txt: one row per run, then the mean per law, test and size)."""
import argparse
import copy
import pathlib
import statistics
import sys
import tomllib

ROOT = pathlib.Path(__file__).resolve().parent.parent
ROCK = ROOT / "data_synthetic" / "dem" / "rock"
FACTORS = (1.26, 1.0, 0.79)  # radius factors: about 0.5, 1 and 2 x the spheres


def variant(base, law, factor, seed):
    scene = copy.deepcopy(base)
    scene["specimen"]["particle_radius"] *= factor
    scene["specimen"]["seed"] = seed
    scene["contact"]["normal_stiffness"] *= factor
    scene["bond"]["normal_stiffness"] /= factor
    scene["bond"]["shear_stiffness"] /= factor
    scene["bond"]["model"] = law
    if law != "flat_joint":
        scene.pop("flat_joint", None)
    if scene["scene"]["kind"] == "bdt":
        scene["loading"]["strain_rate"] = 5.0
    return scene


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build", nargs="?", default="build/release")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--laws", default="flat_joint,parallel")
    ap.add_argument("--out", default=str(ROOT / "docs" / "bench" / "resolution_study.txt"))
    a = ap.parse_args()
    sys.path.insert(0, str(pathlib.Path(a.build).resolve() / "python"))
    import rocklab

    rows, lines = [], []
    header = ("law", "test", "radius_factor", "seed", "particles", "peak_MPa", "E_GPa", "nu",
              "crack_start", "steps", "wall_s")
    lines.append(" ".join(header))
    for law in a.laws.split(","):
        for test in ("uct", "bdt"):
            base = tomllib.loads((ROCK / f"{test}.toml").read_text())
            for factor in FACTORS:
                for seed in range(1, a.seeds + 1):
                    r = rocklab.dem.run(variant(base, law, factor, seed))["results"]
                    row = (law, test, factor, seed, r["particles"], r["peak_stress_Pa"] / 1e6,
                           (r["youngs_modulus_Pa"] or 0) / 1e9, r["poisson_ratio"] or 0,
                           r["crack_start_y_over_R"] if r["crack_start_y_over_R"] is not None
                           else float("nan"), r["steps"], r["wall_time_s"])
                    rows.append(row)
                    lines.append(" ".join(f"{v:.4g}" if isinstance(v, float) else str(v)
                                          for v in row))
                    print(lines[-1], flush=True)
    lines.append("")
    lines.append("law test radius_factor particles peak_MPa_mean peak_MPa_sd peak_over_reference")
    for law in a.laws.split(","):
        for test in ("uct", "bdt"):
            ref = statistics.mean(r[5] for r in rows if r[:3] == (law, test, 1.0))
            for factor in FACTORS:
                peaks = [r[5] for r in rows if r[:3] == (law, test, factor)]
                n = statistics.mean(r[4] for r in rows if r[:3] == (law, test, factor))
                sd = statistics.stdev(peaks) if len(peaks) > 1 else 0.0
                lines.append(f"{law} {test} {factor} {n:.0f} {statistics.mean(peaks):.4g} "
                             f"{sd:.3g} {statistics.mean(peaks) / ref:.3f}")
    pathlib.Path(a.out).write_text("\n".join(lines) + "\n")
    print("\n".join(lines[-(2 + 2 * len(FACTORS) * len(a.laws.split(","))):]))


if __name__ == "__main__":
    main()
