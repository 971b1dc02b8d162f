"""The bonded-particle DEM: rocklab.dem.Scene, run, study and grains, the library behind
`rocklab dem`."""
import os
from typing import Any, Callable, Optional

from . import _config, _rocklab
from ._config import Config

Progress = Optional[Callable[[str, int, int], Optional[bool]]]


class Scene:
    """A DEM scene read from a TOML path or a dict, checked when it is made (a bad scene raises
    rocklab.ConfigError then, with the CLI's messages), and run as often as asked.

        scene = rocklab.dem.Scene("data_synthetic/dem/bdt/scene.toml")
        scene.config["bond"]["tensile_strength"]       # the effective config, defaults included
        r = scene.run(progress=lambda label, done, total: done < 10_000)   # False stops it
    """

    def __init__(self, config: Config):
        self._source = _config.source(config, "scene")
        self.config: dict[str, Any] = _rocklab.dem_config(*self._source)

    def run(self, progress: Progress = None, interval: float = 0.5) -> dict[str, Any]:
        """Runs the scene to its stop rule: what rocklab.dem.run returns (results, config,
        history, cracks and the particles' last state)."""
        return _rocklab.dem_run(*self._source, progress, float(interval))


def run(config: Config, progress: Progress = None, interval: float = 0.5) -> dict[str, Any]:
    """Runs a DEM scene to its stop rule as `rocklab dem run SCENE` does (no files written).

    config: a path to a scene TOML file, or a dict of its tables.
    progress: None, or a callable progress(label, done, total), called at most every `interval`
      seconds and at the end; an exception it raises is raised once the run is over; an answer
      of False stops the run at its next history row (stopped_by "stopped by the caller").
    Returns {"results": summary.json's results, "config": the effective config,
             "history": numpy arrays of history.csv's columns (time, stress, axial_strain,
                        broken_tension, energies, ...),
             "cracks": the broken bonds (time, x, y, z, stress_at_break as arrays, mode a list),
             "particles": the last state (position, velocity, angular_velocity n x 3; radius,
                          damage, grain)}.
    The GIL is released while the scene runs. Raises rocklab.ConfigError for a bad scene and
    rocklab.NumericalError for a run that blows up.
    """
    path, text, name, base = _config.source(config, "scene")
    return _rocklab.dem_run(path, text, name, base, progress, float(interval))


def study(config: Config, out: "os.PathLike[str] | str", realisations: int = 24, threads: int = 0,
          force: bool = False, progress: Progress = None, interval: float = 0.5) -> dict[str, Any]:
    """Runs `realisations` seeds of a scene and writes what `rocklab dem study SCENE -n N --out
    OUT` writes into `out` (summary.json, realisations.csv, the crack maps, weibull.png).

    threads: realisations at a time (0: the machine's cores). force: replace an existing `out`
    (never one that holds the scene). Returns {"results": the study's summary.json results
    (peak_stress_Pa mean/std/min/max, its Weibull fit, crack start fractions, tortuosity, ...),
    "folder": out}.
    """
    path, text, name, base = _config.source(config, "scene")
    return _rocklab.dem_study(path, text, name, base, int(realisations), int(threads),
                              os.fspath(out), bool(force), progress, float(interval))


def grains(config: Config, out: "os.PathLike[str] | str", force: bool = False) -> dict[str, Any]:
    """Draws a scene's grains and writes what `rocklab dem grains` writes into `out`
    (grains.csv, grains.png, grains.vtu, summary.json). Returns {"results", "folder"}."""
    path, text, name, base = _config.source(config, "scene")
    return _rocklab.dem_grains(path, text, name, base, os.fspath(out), bool(force))
