"""The calibration's search with a Python model: rocklab.calibrate.search, the search behind
`rocklab calibrate` (a space-filling design, a quadratic surrogate's trust region, BOBYQA) with
the user's own simulator in the DEM's place."""
from typing import Any, Callable, Mapping, Sequence

from . import _rocklab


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
