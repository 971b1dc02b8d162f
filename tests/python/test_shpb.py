"""rocklab.shpb.reduce against `rocklab shpb reduce` on the same records: the same numbers."""
import csv
import json
import tomllib

import numpy as np
import pytest

import rocklab

# The run's own clock is not a result.
VOLATILE = {"wall_time_s"}


def strip(d):
    return {k: v for k, v in d.items() if k not in VOLATILE}


@pytest.mark.parametrize("case", ["cylinder", "disc", "shaped"])
def test_reduce_gives_the_cli_numbers(cli, virtual_tests, tmp_path, case):
    config = virtual_tests[case] / "shpb.toml"
    cli("shpb", "reduce", config, "--out", tmp_path / "cli")
    summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    r = rocklab.shpb.reduce(config)
    # Bit for bit: one library computed both, JSON keeps every double's digits.
    assert strip(r["results"]) == strip(summary["results"])
    with open(tmp_path / "cli" / "history.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(r["history"]["time"])
    for column, key in (("time_s", "time"), ("stress_Pa", "stress"), ("strain", "strain"),
                        ("strain_rate_per_s", "strain_rate"), ("back_force_N", "back_force")):
        np.testing.assert_array_equal(np.array([float(row[column]) for row in rows]),
                                      r["history"][key])


def test_a_dict_and_arrays_give_what_the_file_gives(virtual_tests):
    """The same config as a dict, and the record as numpy arrays (the virtual test's strains)."""
    path = virtual_tests["cylinder"] / "shpb.toml"
    from_file = rocklab.shpb.reduce(path)
    config = tomllib.loads(path.read_text())
    config["signals"]["file"] = str(virtual_tests["cylinder"] / "signals.csv")
    assert rocklab.shpb.reduce(config)["results"] == from_file["results"]
    data = np.genfromtxt(virtual_tests["cylinder"] / "signals.csv", delimiter=",", names=True)
    del config["signals"]
    arrays = {"time": data["time_s"], "incident": data["incident"],
              "transmitted": data["transmitted"]}
    from_arrays = rocklab.shpb.reduce(config, signals=arrays)
    assert from_arrays["results"]["peak_stress_Pa"] == pytest.approx(
        from_file["results"]["peak_stress_Pa"], rel=1e-12)
    np.testing.assert_allclose(from_arrays["history"]["stress"], from_file["history"]["stress"],
                               rtol=1e-12)


def test_a_bad_key_raises_config_error_with_the_cli_message(virtual_tests):
    config = tomllib.loads((virtual_tests["cylinder"] / "shpb.toml").read_text())
    config["bars"]["density"] = -1.0
    config["bars"]["diamter"] = 0.02
    with pytest.raises(rocklab.ConfigError) as info:
        rocklab.shpb.reduce(config)
    keys = {e["key"] for e in info.value.errors}
    assert keys == {"bars.density", "bars.diamter"}
    assert "must be > 0" in str(info.value)
    assert "did you mean 'diameter'?" in str(info.value)
    assert isinstance(info.value, ValueError)


def test_nan_in_the_arrays_is_an_input_error_at_its_sample(virtual_tests):
    config = tomllib.loads((virtual_tests["cylinder"] / "shpb.toml").read_text())
    del config["signals"]
    t = np.arange(4000) * 1e-7
    incident = np.zeros_like(t)
    incident[1234] = np.nan
    with pytest.raises(rocklab.ConfigError) as info:
        rocklab.shpb.reduce(config, signals={"time": t, "incident": incident,
                                             "transmitted": np.zeros_like(t)})
    assert info.value.errors[0]["line"] == 1234
    assert "not finite" in info.value.errors[0]["what"]


def test_version_is_the_cli_version(cli):
    assert rocklab.__version__ in cli("--version").stdout
