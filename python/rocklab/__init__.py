"""rocklab for Python: the C++ libraries behind the rocklab CLI, called in process.

    import rocklab
    r = rocklab.shpb.reduce("data_synthetic/shpb/cylinder/out/shpb.toml")
    r["results"]["peak_stress_Pa"], r["history"]["stress"]       # a float, a numpy array
    run = rocklab.dem.run({"scene": {"kind": "bdt"}, ...}, progress=print)

A config is a path to a TOML file or a dict of the same tables; a bad one raises ConfigError
with the messages the CLI prints (.errors: file, line, column, key, what, expected). Results are
the CLI's summary.json results, plus the histories as numpy arrays.
"""
from . import _rocklab
from ._rocklab import ConfigError, NumericalError, __version__
from . import calibrate, dem, dic, shpb

__all__ = ["ConfigError", "NumericalError", "__version__", "calibrate", "dem", "dic", "shpb"]
