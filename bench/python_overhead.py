#!/usr/bin/env python3
"""What the Python package costs against the CLI it replaces, in CPU time, for the same work: a
small DEM run (data_synthetic/dem/bdt, 313 spheres, to its post-peak drop) and the reduction of
a 1e6-sample bar record (the virtual cylinder test of data_synthetic/shpb/cylinder recorded at
1 GHz for 1 ms). The CLI also writes its files (CSV, plots through gnuplot); the package returns
the same numbers in memory. Runs alternate CLI and package, `--repetitions` times; the table
gives medians of CPU seconds (user + system: the CLI's from its rusage, children included; the
package's from time.process_time around the call, in this process).

Usage: PYTHONPATH=build/release/python bench/python_overhead.py [BUILD_DIR] [--repetitions N]
Writes docs/bench/python_overhead.txt."""
import argparse
import pathlib
import resource
import statistics
import subprocess
import tempfile
import time
import tomllib

ROOT = pathlib.Path(__file__).resolve().parent.parent
DATA = ROOT / "data_synthetic"


def cli_cpu(argv):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(argv, check=True, capture_output=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def package_cpu(call):
    t0 = time.process_time()
    call()
    return time.process_time() - t0


def long_record(exe, work):
    """A 1e6-sample record: the cylinder's virtual test at 1 GHz for 1 ms, no plots needed."""
    synth = tomllib.loads((DATA / "shpb" / "cylinder" / "synth.toml").read_text())
    synth.setdefault("recorder", {}).update({"sample_rate": 1e9, "duration": 1e-3})
    from rocklab._config import to_toml

    (work / "synth.toml").write_text(to_toml(synth))
    subprocess.run([exe, "--quiet", "--force", "synth", "shpb", work / "synth.toml", "--out",
                    work / "record"], check=True, capture_output=True)
    return work / "record" / "shpb.toml"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build", nargs="?", default="build/release")
    ap.add_argument("--repetitions", type=int, default=5)
    a = ap.parse_args()
    exe = str(pathlib.Path(a.build).resolve() / "apps" / "rocklab")
    import rocklab

    work = pathlib.Path(tempfile.mkdtemp(prefix="rocklab_python_bench_"))
    record = long_record(exe, work)
    samples = len(open(work / "record" / "signals.csv").readlines()) - 1
    scene = DATA / "dem" / "bdt" / "scene.toml"
    cases = {
        "dem run, bdt (313 spheres)": (
            [exe, "--quiet", "--force", "dem", "run", scene, "--out", work / "dem"],
            lambda: rocklab.dem.run(scene)),
        f"shpb reduce, {samples:,} samples": (
            [exe, "--quiet", "--force", "shpb", "reduce", record, "--out", work / "reduce"],
            lambda: rocklab.shpb.reduce(record)),
    }
    lines = ["| work | CLI CPU s | package CPU s | package / CLI |", "|---|---|---|---|"]
    for name, (argv, call) in cases.items():
        cli, package = [], []
        for _ in range(a.repetitions):
            cli.append(cli_cpu(argv))
            package.append(package_cpu(call))
        c, p = statistics.median(cli), statistics.median(package)
        lines.append(f"| {name} | {c:.3f} | {p:.3f} | {p / c:.2f} |")
        print(lines[-1], flush=True)
    out = ROOT / "docs" / "bench" / "python_overhead.txt"
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
