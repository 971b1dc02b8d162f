"""Types of the extension module (python/bindings.cpp); use the rocklab package's functions."""
from typing import Any, Callable, Mapping, Optional, Sequence

__version__: str

class ConfigError(ValueError):
    errors: list[dict[str, Any]]  # file, line, column, key, what, expected

class NumericalError(RuntimeError):
    step: Optional[int]
    time: Optional[float]
    entity: Optional[int]

Progress = Optional[Callable[[str, int, int], Optional[bool]]]

def shpb_reduce(path: Optional[str], text: str, name: str, base_dir: str,
                signals: Optional[Mapping[str, Any]]) -> dict[str, Any]: ...
def dem_run(path: Optional[str], text: str, name: str, base_dir: str, progress: Progress,
            interval: float) -> dict[str, Any]: ...
def dem_study(path: Optional[str], text: str, name: str, base_dir: str, realisations: int,
              threads: int, out: str, force: bool, progress: Progress,
              interval: float) -> dict[str, Any]: ...
def dem_grains(path: Optional[str], text: str, name: str, base_dir: str, out: str,
               force: bool) -> dict[str, Any]: ...
def dic_track(path: Optional[str], text: str, name: str, base_dir: str,
              frames: Optional[Mapping[str, Any]]) -> dict[str, Any]: ...
def dic_frames(path: Optional[str], text: str, name: str, base_dir: str) -> dict[str, Any]: ...
def calibrate_search(parameters: Sequence[Mapping[str, Any]], targets: Sequence[Mapping[str, Any]],
                     simulate: Callable[[dict[str, float], int, int], Mapping[str, Any]],
                     budget: int, realisations: int, seed: int) -> dict[str, Any]: ...
def calibrate_run(config: str, out: str, force: bool, resume: bool, worker: list[str],
                  progress: Optional[Callable[[str, int, int], Optional[bool]]],
                  interval: float) -> dict[str, Any]: ...
def calibrate_worker() -> None: ...
