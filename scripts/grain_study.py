#!/usr/bin/env python3
"""The heterogeneity study of docs/dem.md: `rocklab dem study` over variants of one grain scene
(cement factor, Weibull shape of the bond strengths), a table of what came out, and the pictures.

Usage: scripts/grain_study.py [BUILD_DIR] [--realisations N] [--work DIR] [--bond flat_joint]
                              [--threads N]
Writes docs/bench/grain_study.txt and docs/images/grains_*.png (the grain map, crack paths at
C_f 0.25 and 0.75, Weibull plots at m = 2 and 20). `--bond flat_joint` reruns the study with the
flat joint as the bond law, the same strengths (sigma_c and the cohesion are the parallel bond's
tensile and shear strengths) and stiffnesses: docs/bench/grain_study_flat_joint.txt and
docs/images/grains_fj_*.png. Runs on the Python package of BUILD_DIR
(BUILD_DIR/python): each variant a dict handed to rocklab.dem.study, which writes the study's
folder as `rocklab dem study` does."""
import argparse
import json
import pathlib
import shutil
import sys
import tomllib

ROOT = pathlib.Path(__file__).resolve().parent.parent
BASE = ROOT / "data_synthetic" / "dem" / "bdt_grains" / "scene.toml"

# (label, cement factor, shape m of the tensile and shear strength laws)
VARIANTS = [
    ("cement", 0.25, 5), ("cement", 0.50, 5), ("cement", 0.75, 5),
    ("heterogeneity", 0.50, 2), ("heterogeneity", 0.50, 20), ("heterogeneity", 0.50, 1e6),
    ("combined", 0.25, 2), ("combined", 0.75, 20),
]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build", nargs="?", default="build/release")
    ap.add_argument("--realisations", type=int, default=24)
    ap.add_argument("--work", default="/tmp/rocklab_grain_study")
    ap.add_argument("--bond", choices=["parallel", "flat_joint"], default="parallel")
    ap.add_argument("--threads", type=int, default=0, help="runs at a time (0: one a core)")
    a = ap.parse_args()
    suffix = "" if a.bond == "parallel" else "_flat_joint"
    prefix = "grains_" if a.bond == "parallel" else "grains_fj_"
    sys.path.insert(0, str(pathlib.Path(a.build).resolve() / "python"))
    import rocklab

    work = pathlib.Path(a.work) / a.bond
    work.mkdir(parents=True, exist_ok=True)
    base = tomllib.loads(BASE.read_text())
    rows = []
    outs = {}
    for label, cf, m in VARIANTS:
        scene = json.loads(json.dumps(base))
        scene["grains"]["cement_factor"] = cf
        scene["weibull"]["tensile_strength"]["shape"] = m
        scene["weibull"]["shear_strength"]["shape"] = m
        scene["bond"]["model"] = a.bond
        out = work / f"cf{cf:g}_m{m:g}"
        r = rocklab.dem.study(scene, out, realisations=a.realisations, threads=a.threads,
                              force=True)["results"]
        outs[(cf, m)] = out
        p, t, s = r["peak_stress_Pa"], r["tortuosity"], r["crack_start_fraction"]
        w = r["peak_stress_weibull"]
        rows.append(f"| {label} | {cf:g} | {m:g} | {r['succeeded']} | {p['mean'] * 1e-6:.2f} +- {p['std'] * 1e-6:.2f} | "
                    f"{p['std'] / p['mean'] * 100:.1f} | "
                    f"{w['modulus']:.3g} ({w['modulus_interval'][0]:.3g}-{w['modulus_interval'][1]:.3g}) | "
                    f"{r['crack_damage_over_peak']['mean']:.2f} | {s['contact'] * 100:.0f} / {s['between'] * 100:.0f} / "
                    f"{s['centre'] * 100:.0f} | {t['mean']:.3f} +- {t['std']:.3f} | {r['broken_cement_fraction']['mean']:.2f} | "
                    f"{r['wall_time_s']:.0f} |")
    header = ("| varied | C_f | m (strengths) | runs | peak (MPa) | CoV (%) | Weibull m of peaks (95 %) | "
              "crack damage / peak | first macro crack at contact / between / centre (%) | tortuosity | "
              "cement share of breaks | wall s |\n|---|---|---|---|---|---|---|---|---|---|---|---|")
    table = header + "\n" + "\n".join(rows) + "\n"
    (ROOT / "docs" / "bench" / f"grain_study{suffix}.txt").write_text(
        f"scripts/grain_study.py --realisations {a.realisations} --bond {a.bond}, base scene "
        f"{BASE.relative_to(ROOT)}\n\n" + table)
    print(table)
    images = ROOT / "docs" / "images"
    if a.bond == "parallel":  # the grains do not depend on the bond law
        rocklab.dem.grains(BASE, work / "map", force=True)
        shutil.copy(work / "map" / "grains.png", images / "grains_map.png")
    shutil.copy(outs[(0.25, 5)] / "cracks" / "realisation_000.png", images / f"{prefix}crack_cf0.25.png")
    shutil.copy(outs[(0.75, 5)] / "cracks" / "realisation_000.png", images / f"{prefix}crack_cf0.75.png")
    shutil.copy(outs[(0.5, 2)] / "weibull.png", images / f"{prefix}weibull_m2.png")
    shutil.copy(outs[(0.5, 20)] / "weibull.png", images / f"{prefix}weibull_m20.png")


if __name__ == "__main__":
    main()
