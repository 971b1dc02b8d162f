"""A worker process of rocklab.calibrate.run: serves the calibration's DEM runs on stdin and
stdout (what `rocklab calibrate-worker` does for the CLI) until its calibration closes stdin."""
import os
import sys

from . import _rocklab


def command() -> list[str]:
    """The command that starts a worker with this interpreter and this package."""
    parent = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    code = f"import sys; sys.path.insert(0, {parent!r}); from rocklab import _worker; _worker.serve()"
    return [sys.executable, "-c", code]


def serve() -> None:
    _rocklab.calibrate_worker()
