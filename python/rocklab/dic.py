"""Digital image correlation: rocklab.dic.track, the library behind `rocklab dic track`."""
from typing import Any, Optional, Sequence

from . import _config, _rocklab
from ._config import Config


def track(config: Config, frames: Optional[Sequence[Any]] = None,
          times: Optional[Sequence[float]] = None) -> dict[str, Any]:
    """Tracks a frame sequence as `rocklab dic track CONFIG` does (no files written).

    config: a path to a DIC TOML file, or a dict of its tables.
    frames: None to read the frames [images] names; or a sequence of 2-D numpy arrays of grey
      levels (uint16 arrays count as 16-bit), the first the reference; then the config needs no
      [images] folder, and `times` (s, one a frame) or images.frame_rate gives the frames'
      times (else the frame index).
    Returns {"results": summary.json's results (valid fraction, mean ZNCC, crack onset, ...),
             "config", "times": the frames' times,
             "fields": {"x", "y": the grid (rows, cols) in px; "u", "v", "exx", "eyy", "exy",
                        "e1", "e2", "zncc", "sigma_u", "sigma_v", "valid": (frames, rows, cols);
                        "noise": one a frame}}.
    """
    given = None
    if frames is not None:
        given = {"frames": list(frames), "times": None if times is None else list(times)}
        if isinstance(config, dict):
            images = config.get("images", {})
            if "folder" not in images and "file" not in images:
                config = {**config, "images": {"folder": "<arrays>", **images}}
    path, text, name, base = _config.source(config, "dic")
    return _rocklab.dic_track(path, text, name, base, given)


def frames(config: Config) -> dict[str, Any]:
    """The frames a DIC config's [images] names (a folder of images, a multi-page TIFF or
    OME-TIFF, a Phantom cine, a video), as numpy arrays (uint8, or uint16 for 16-bit files),
    with their times: {"frames": [arrays], "times": [s]}."""
    path, text, name, base = _config.source(config, "dic")
    return _rocklab.dic_frames(path, text, name, base)
