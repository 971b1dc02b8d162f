"""Split-Hopkinson bar reduction: rocklab.shpb.reduce, the library behind `rocklab shpb reduce`,
and the readers of the records it reduces (record, read_scope, read_lanl_raw)."""
import os
from typing import Any, Mapping, Optional

from . import _config, _rocklab
from ._config import Config


def reduce(config: Config, signals: Optional[Mapping[str, Any]] = None) -> dict[str, Any]:
    """Reduces a bar record as `rocklab shpb reduce CONFIG` does.

    config: a path to a reduction TOML file, or a dict of its tables.
    signals: None to read the file the config names ([signals] file), or a dict of numpy arrays
      {"time": s, "incident": strain, "transmitted": strain} (strain compression positive, a
      uniform time base); with arrays the config needs no [signals] file.
    Returns {"results": summary.json's results, "config": the effective config,
             "history": {"time", "stress", "strain", "strain_rate", "incident", "reflected",
                         "transmitted", "front_force", "back_force", "stress_1wave", ...}}
    as numpy arrays on the specimen clock (SI units). Raises rocklab.ConfigError for bad input.
    """
    if signals is not None:
        import numpy as np  # the results' arrays need it too; `import rocklab` alone does not

        signals = {k: np.asarray(signals[k], dtype=float) for k in ("time", "incident", "transmitted")}
        if isinstance(config, dict):
            config = {**config, "signals": {"file": "<arrays>", **config.get("signals", {})}}
    path, text, name, base = _config.source(config, "shpb")
    return _rocklab.shpb_reduce(path, text, name, base, signals)


def record(config: Config) -> dict[str, Any]:
    """The bar record a reduce config reads, as the reduction sees it before it reduces: the
    config's [signals] file (a CSV table, a LANL .raw file, a scope export) with its gauges.

    Returns {"source": the file, "raw_unit": "strain" or "V", "time": s, "incident",
             "transmitted": each bar's strain (compression positive, the mean of its gauges in
             use), "gauges": [{"column", "bar", "use", "dropped" (why the reduction left it out:
             clipped), "clip_level", "raw" (file units), "strain"}, ...]} as numpy arrays.
    """
    path, text, name, base = _config.source(config, "shpb")
    return _rocklab.shpb_record(path, text, name, base)


def read_scope(path: "os.PathLike[str] | str") -> list[dict[str, Any]]:
    """Every trace of an oscilloscope export (Tektronix .isf or .csv, LeCroy .trc, PicoScope
    .csv; the format from the file): [{"name", "time": s, "volts", "low", "high": the recorder's
    range where the file tells it, else None}, ...]. A file that does not follow its format
    raises rocklab.ConfigError naming the file and what is wrong."""
    return _rocklab.shpb_read_scope(os.fspath(path))


def read_lanl_raw(path: "os.PathLike[str] | str") -> dict[str, Any]:
    """A LANL HopPyBar-style .raw file: {"properties": its name -> value pairs as written,
    "time": s, "incident", "transmitted": the two waveforms in volts}."""
    return _rocklab.shpb_read_lanl_raw(os.fspath(path))
