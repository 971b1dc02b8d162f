"""rocklab.dic.track against `rocklab dic track`: the same results and fields."""
import json
import tomllib

import numpy as np
import pytest

import rocklab
from conftest import DATA

h5py = pytest.importorskip("h5py", reason="python3-h5py is not installed")


@pytest.fixture(scope="module")
def speckle(cli, tmp_path_factory):
    top = tmp_path_factory.mktemp("speckle")
    cli("synth", "speckle", DATA / "dic" / "strain" / "synth.toml", "--out", top / "synth")
    cli("dic", "track", top / "synth" / "dic.toml", "--out", top / "cli")
    return top


def test_track_gives_the_cli_results_and_fields(speckle):
    summary = json.loads((speckle / "cli" / "summary.json").read_text())
    r = rocklab.dic.track(speckle / "synth" / "dic.toml")
    assert r["results"] == summary["results"]
    with h5py.File(speckle / "cli" / "fields.h5", "r") as f:
        u = f["u"][()]
        assert u.size == r["fields"]["u"].size
        np.testing.assert_array_equal(u.reshape(r["fields"]["u"].shape), r["fields"]["u"])


def test_frames_as_arrays_track_as_the_files_do(speckle):
    config = tomllib.loads((speckle / "synth" / "dic.toml").read_text())
    config["images"]["folder"] = str(speckle / "synth" / "frames")
    loaded = rocklab.dic.frames(config)
    assert loaded["frames"][0].dtype in (np.uint8, np.uint16)
    from_files = rocklab.dic.track(config)
    del config["images"]["folder"], config["images"]["pattern"]
    from_arrays = rocklab.dic.track(config, frames=loaded["frames"], times=loaded["times"])
    assert from_arrays["results"]["valid_fraction"] == from_files["results"]["valid_fraction"]
    np.testing.assert_array_equal(from_arrays["fields"]["exx"], from_files["fields"]["exx"])
    # The last frame's strain where valid: synth.toml strains the speckle homogeneously to
    # exx = 0.5 %, eyy = -0.15 %; Green-Lagrange exx = e + e^2 / 2 = 0.0050125 (DIC: within 1e-4).
    f = from_files["fields"]
    valid = f["valid"][-1]
    assert abs(np.median(f["exx"][-1][valid]) - 0.0050125) < 1e-4
    assert abs(np.median(f["eyy"][-1][valid]) - (-0.0015 + 0.0015 ** 2 / 2)) < 1e-4


def test_one_frame_is_refused():
    with pytest.raises(ValueError, match="at least two frames"):
        rocklab.dic.track({"images": {}, "roi": {"shape": "rectangle", "size": [40, 40]}},
                          frames=[np.zeros((64, 64), np.uint8)])
