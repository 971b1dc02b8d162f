"""Opens a file written by core::H5Writer with h5py and checks values and attributes."""
import sys

import h5py

with h5py.File(sys.argv[1], "r") as f:
    u = f["/fields/u_x"]
    assert u.shape == (2, 3), u.shape
    assert abs(u[1, 2] - 1.25) < 1e-15, u[1, 2]
    assert u.attrs["units"] == "m", u.attrs["units"]
    assert u.attrs["description"] == "horizontal displacement"
    assert f["/frames/f0"][0, 1] == 4095 and f["/frames/f0"].dtype == "uint16"
    assert f.attrs["rocklab_version"] == "test"
    assert f["/fields"].attrs["frame_rate"] == 663000.0
print("h5py read the file")
