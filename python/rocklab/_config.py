"""A config as the C++ readers take it: a path to a TOML file, or a dict written as TOML."""
import json
import math
import os
from pathlib import Path
from typing import Any, Union

# A config: a path to its TOML file, or a dict of its tables.
Config = Union[str, "os.PathLike[str]", dict[str, Any]]


def _value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        if isinstance(v, float) and not math.isfinite(v):
            return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")
        return repr(v)
    if isinstance(v, (str, os.PathLike)):
        return json.dumps(os.fspath(v))
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if hasattr(v, "tolist"):  # a numpy array or scalar
        return _value(v.tolist())
    raise TypeError(f"a config value of type {type(v).__name__} ({v!r}) cannot be written as TOML")


def _tables_of(v):
    return isinstance(v, (list, tuple)) and len(v) > 0 and all(isinstance(x, dict) for x in v)


def to_toml(table, prefix=""):
    """TOML text of a dict: scalars first, then sub-tables [a.b] and arrays of tables [[a]]."""
    lines = []
    for k, v in table.items():
        if not isinstance(v, dict) and not _tables_of(v):
            lines.append(f"{k} = {_value(v)}")
    for k, v in table.items():
        name = f"{prefix}.{k}" if prefix else k
        if isinstance(v, dict):
            lines.append(f"\n[{name}]")
            lines.append(to_toml(v, name))
        elif _tables_of(v):
            for item in v:
                lines.append(f"\n[[{name}]]")
                lines.append(to_toml(item, name))
    return "\n".join(line for line in lines if line != "")


def source(config, name):
    """(path, text, name, base_dir) for the C++ side: a file's path, or a dict's TOML text with
    relative paths taken from the working directory."""
    if isinstance(config, (str, os.PathLike)):
        return os.fspath(config), "", os.fspath(config), str(Path(config).parent)
    if isinstance(config, dict):
        return None, to_toml(config), f"<{name} dict>", os.getcwd()
    raise TypeError(f"a config is a path or a dict, not {type(config).__name__}")
