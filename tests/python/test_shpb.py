"""rocklab.shpb.reduce against `rocklab shpb reduce` on the same records: the same numbers."""
import csv
import json
import tomllib

import numpy as np
import pytest

import rocklab
from conftest import DATA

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


def test_the_record_is_what_the_reduction_reduces(virtual_tests):
    """rocklab.shpb.record gives the strains the reduction reads: reduced as arrays, they give
    the file's readings (to round-off: the arrays' time base is recomputed from their times)."""
    path = virtual_tests["cylinder"] / "shpb.toml"
    rec = rocklab.shpb.record(path)
    assert rec["raw_unit"] == "strain" and len(rec["time"]) == len(rec["incident"]) > 1000
    assert [g["bar"] for g in rec["gauges"]] == ["incident", "transmitted"]
    np.testing.assert_array_equal(rec["gauges"][0]["strain"], rec["incident"])
    config = tomllib.loads(path.read_text())
    config.pop("signals")
    config["signals"] = {}
    given = rocklab.shpb.reduce(config, signals=rec)["results"]
    expected = rocklab.shpb.reduce(path)["results"]
    assert given["peak_stress_Pa"] == pytest.approx(expected["peak_stress_Pa"], rel=1e-9)


def test_scope_traces_are_the_records_raw_volts(cli, tmp_path):
    """A LeCroy export (data_synthetic/shpb/scope) read alone gives the volts the reduce config's
    record holds as its gauges' raw values, on the same times."""
    cli("synth", "shpb", DATA / "shpb" / "scope" / "synth.toml", "--out", tmp_path / "scope")
    rec = rocklab.shpb.record(tmp_path / "scope" / "shpb.toml")
    assert rec["raw_unit"] == "V"
    for gauge, trc in zip(rec["gauges"], ("C1.trc", "C2.trc")):
        (trace,) = rocklab.shpb.read_scope(tmp_path / "scope" / trc)
        np.testing.assert_array_equal(trace["volts"][: len(gauge["raw"])], gauge["raw"])
        assert trace["low"] < 0 < trace["high"]  # the grid's edges, from the descriptor
        assert trace["time"][1] - trace["time"][0] == pytest.approx(rec["time"][1] - rec["time"][0])
    with pytest.raises(ValueError, match="not a scope export"):
        rocklab.shpb.read_scope(tmp_path / "scope" / "shpb.toml")


LANL = DATA.parent.parent / "shared" / "data" / "lanl_hoppybar_cu" / "20061201_1148HE_CuOFE_273K.raw"


@pytest.mark.skipif(not LANL.exists(), reason="../shared/data is not beside the clone")
def test_a_lanl_raw_file_reads_as_its_readme_says():
    raw = rocklab.shpb.read_lanl_raw(LANL)
    # README: t0 = -5.00E-05 s, dt = 1.00E-07 s, 5000 voltages a waveform; gains 200, 8 V.
    assert len(raw["incident"]) == len(raw["transmitted"]) == 5000
    assert raw["time"][0] == pytest.approx(-5e-5) and raw["time"][1] - raw["time"][0] == pytest.approx(1e-7)
    assert float(raw["properties"]["Incident Bar Excitation Voltage(V)"]) == 8
