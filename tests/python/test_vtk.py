"""The DEM's VTK files read back by the VTK library itself (Debian's python3-vtk9), as ParaView
reads them: binary appended, zlib-compressed arrays."""
import csv
import json
import re

import numpy as np
import pytest

from conftest import DATA

vtk = pytest.importorskip("vtkmodules.vtkIOXML", reason="python3-vtk9 is not installed")
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402


def read(path):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(path))
    reader.Update()
    assert reader.GetErrorCode() == 0, path
    return reader.GetOutput()


def test_particles_bonds_and_cracks_read_back(cli, tmp_path):
    cli("dem", "run", DATA / "dem" / "bdt" / "scene.toml", "--out", tmp_path / "run")
    run = tmp_path / "run"
    results = json.loads((run / "summary.json").read_text())["results"]
    pvd = (run / "particles.pvd").read_text()
    last = re.findall(r'file="(vtk/particles_\d+\.vtu)"', pvd)[-1]
    particles = read(run / last)
    assert particles.GetNumberOfPoints() == results["particles"]
    assert particles.GetNumberOfCells() == results["particles"]
    radius = vtk_to_numpy(particles.GetPointData().GetArray("radius"))
    assert radius.dtype == np.float64 and np.all(radius > 0)
    damage = vtk_to_numpy(particles.GetPointData().GetArray("damage"))
    assert 0 < damage.max() <= 1

    bonds = read(run / last.replace("particles_", "bonds_"))
    assert bonds.GetNumberOfCells() == results["bonds"]
    assert bonds.GetCellType(0) == 3  # VTK_LINE
    state = vtk_to_numpy(bonds.GetCellData().GetArray("state"))
    # The last state's broken bonds are the run's breaks, by mode (1 tension, 2 shear).
    assert np.count_nonzero(state == 1) == results["broken_bonds_tension"]
    assert np.count_nonzero(state == 2) == results["broken_bonds_shear"]
    assert "vtk/bonds_" in (run / "bonds.pvd").read_text()

    cracks = read(run / "cracks.vtu")
    with open(run / "cracks.csv") as f:
        rows = list(csv.DictReader(f))
    assert cracks.GetNumberOfPoints() == len(rows)
    time = vtk_to_numpy(cracks.GetPointData().GetArray("time"))
    np.testing.assert_array_equal(time, [float(r["time_s"]) for r in rows])
    x = vtk_to_numpy(cracks.GetPoints().GetData())[:, 0]
    np.testing.assert_array_equal(x, [float(r["x_m"]) for r in rows])
