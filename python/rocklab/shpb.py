"""Split-Hopkinson bar reduction: rocklab.shpb.reduce, the library behind `rocklab shpb reduce`."""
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
