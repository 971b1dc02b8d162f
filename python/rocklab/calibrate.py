"""The calibration: rocklab.calibrate.run, the DEM calibration of `rocklab calibrate`, and
rocklab.calibrate.search, the same search (a space-filling design, a quadratic surrogate's trust
region, BOBYQA) with the user's own simulator in the DEM's place."""
import os
from typing import Any, Callable, Mapping, Optional, Sequence

from . import _rocklab, _worker


def run(config: "os.PathLike[str] | str | None", out: "os.PathLike[str] | str",
        force: bool = False, resume: bool = False,
        progress: Optional[Callable[[str, int, int], Optional[bool]]] = None,
        interval: float = 0.5) -> dict[str, Any]:
    """Calibrates DEM scene keys to measured readings as `rocklab calibrate CONFIG --out OUT`
    does, writing the same folder (journal.jsonl, best.toml, history.csv, history.h5, the plots,
    summary.json).

    config: the calibration config's path (its scenes are read relative to it; a resume reads it
      again, so it is a file, not a dict). resume=True continues the interrupted calibration in
      `out` (config None). force: replace an existing `out`.
    Each DEM run goes to a worker process of this interpreter (unless the config's
    calibration.isolate_runs is false), so a crash of one run fails that evaluation alone.
    progress(label, done, total) is called as evaluations finish.
    Returns {"results": summary.json's results (best_scene_values, objective, targets achieved
             against measured, evaluations, stopped_by, ...), "evaluations": each evaluation's
             record, "folder": out}.
    Raises rocklab.ConfigError for a bad config, before anything is written.
    """
    if resume and config is not None:
        raise ValueError("resume continues the folder's own config: pass config=None")
    if not resume and config is None:
        raise ValueError("a calibration config is needed (or resume=True)")
    return _rocklab.calibrate_run("" if config is None else os.fspath(config), os.fspath(out),
                                  bool(force), bool(resume), _worker.command(), progress,
                                  float(interval))


def search(parameters: Sequence[Mapping[str, Any]], targets: Sequence[Mapping[str, Any]],
           simulate: Callable[[dict[str, float], int, int], Mapping[str, Any]], budget: int = 60,
           realisations: int = 1, seed: int = 1) -> dict[str, Any]:
    """Searches the parameters until the simulated readings match the targets.

    parameters: [{"key": name, "min": lo, "max": hi, "scaling": "linear" | "log"}, ...]
    targets: [{"name": reading, "value": measured, "uncertainty": one sd, "weight": 1}, ...]
    simulate(values, realisations, seed): values a dict key -> value; returns a dict target name
      -> a number, or a list of one number a realisation (seeds seed, seed + 1, ...). An
      exception it raises fails that evaluation (its message kept), not the search.
    Minimises J = sum_t w_t ((s_t - v_t) / u_t)^2 (docs/calibrate.md) within `budget`
    evaluations, stopping early once every target is within its uncertainty.
    Returns {"evaluations": each evaluation's record (values, mean per target, objective, ok,
             failure, stage), "best": its index, "best_values": key -> value, "stopped_by"}.
    """
    return _rocklab.calibrate_search(list(parameters), list(targets), simulate, int(budget),
                                     int(realisations), int(seed))
