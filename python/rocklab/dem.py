"""The bonded-particle DEM: rocklab.dem.run, the library behind `rocklab dem run`."""
from . import _config, _rocklab


def run(config, progress=None, interval=0.5):
    """Runs a DEM scene to its stop rule as `rocklab dem run SCENE` does (no files written).

    config: a path to a scene TOML file, or a dict of its tables.
    progress: None, or a callable progress(label, done, total), called at most every `interval`
      seconds and at the end; an exception it raises is raised once the run is over.
    Returns {"results": summary.json's results, "config": the effective config,
             "history": numpy arrays of history.csv's columns (time, stress, axial_strain,
                        broken_tension, energies, ...),
             "cracks": the broken bonds (time, x, y, z, stress_at_break as arrays, mode a list)}.
    The GIL is released while the scene runs. Raises rocklab.ConfigError for a bad scene and
    rocklab.NumericalError for a run that blows up.
    """
    path, text, name, base = _config.source(config, "scene")
    return _rocklab.dem_run(path, text, name, base, progress, float(interval))
