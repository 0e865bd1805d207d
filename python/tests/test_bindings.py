"""The pybind11 bindings: runs bit-identical to the CLI's, the contact
calibrator, and the engine's particle arrays as numpy views."""
import json
import os

import numpy as np
import pytest

import shearzone as sz
from conftest import TINY, cli


def read(path, name):
    with open(os.path.join(path, name), "rb") as fh:
        return fh.read()


def test_run_with_overrides_is_the_cli_run_bit_for_bit(tmp_path):
    sets = {"run.lambda_end": 0.3, "analysis.lambda_window": [0.1, 0.3]}
    cli_out = str(tmp_path / "cli")
    cli("run", TINY, "--out", cli_out, "--quiet", "--threads", "1",
        "--set", "run.lambda_end=0.3", "--set", "analysis.lambda_window=[0.1, 0.3]")
    run = sz.run(TINY, out=tmp_path / "py", overrides=sets, threads=1)
    assert isinstance(run, sz.Run)
    assert run.config["run"]["lambda_end"] == 0.3  # the override reached the run
    assert run.digest == sz.Run(cli_out).digest
    for name in ("timeseries.csv", "profile.csv", "fields.csv", "segregation.csv", "config.toml"):
        assert read(run.path, name) == read(cli_out, name), name


def test_bad_input_raises_and_writes_nothing(tmp_path):
    with pytest.raises(ValueError, match="did you mean 'run.lambda_end'"):
        sz.run(TINY, out=tmp_path / "bad", overrides=["run.lambda_ed=1"])
    assert not (tmp_path / "bad").exists()


@pytest.mark.parametrize("species,speed,target_e", [("B,B", 0.0248, None), (("A", "B"), 0.1, 0.8)])
def test_contact_calibrator_is_the_cli(species, speed, target_e):
    r = sz.contact(species=species, speed=speed, target_e=target_e)
    args = ["contact", "--species", species if isinstance(species, str) else ",".join(species),
            "--speed", repr(speed), "--json"]
    if target_e is not None:
        args += ["--target-e", repr(target_e)]
        assert r["e"] == pytest.approx(target_e, abs=1e-4)  # A_n solved for the target restitution
        assert r["theory"]["e_pade"] == pytest.approx(target_e, rel=1e-12)
    assert r == json.loads(cli(*args))


@pytest.fixture(scope="module")
def cell():
    return sz.Cell(TINY, threads=1)


def test_cell_stepped_by_hand_is_the_cli_run(tiny_run):
    # A fresh cell, stepped in uneven chunks to the config's lambda_end: the
    # CLI's final state, bit for bit.
    c = sz.Cell(TINY, threads=1)
    assert c.disk_omega == c.config_omega == 0.52
    n = c.shear_steps
    for k in (1, 999, 2000):
        c.step(k)
    c.step(n - 3000)
    assert c.shear_steps_done == n
    assert c.disk_angle == pytest.approx(sz.Run(tiny_run).results["lambda_end"], rel=1e-12)
    assert c.digest() == sz.Run(tiny_run).digest


def test_arrays_are_views_that_see_the_engines_steps(cell):
    x = cell.x
    assert x.shape == (cell.size, 3) and x.dtype == np.float64
    assert not x.flags.owndata and x.base is not None and not x.flags.writeable
    turning = cell.motion == 1
    assert turning.sum() == cell.glued_rotating > 0
    version, x0 = cell.layout_version, x.copy()
    cell.step(1)
    assert cell.layout_version == version  # one step does not re-sort this bed
    assert cell.array("x").ctypes.data == x.ctypes.data  # the same memory, not a copy
    # The view already holds the new positions: the glued turning layer has turned by omega dt.
    dphi = np.arctan2(x[turning, 1], x[turning, 0]) - np.arctan2(x0[turning, 1], x0[turning, 0])
    np.testing.assert_allclose(dphi, cell.disk_omega * cell.dt, rtol=1e-9)
    assert (x[cell.motion == 2] == x0[cell.motion == 2]).all()  # the still layer did not move


def test_disk_speed_changes(cell):
    turning = cell.motion == 1
    cell.set_disk_omega(0.0)
    x0, angle = cell.x.copy(), cell.disk_angle
    cell.step(3)
    assert cell.disk_omega == 0.0 and cell.disk_angle == angle
    assert (cell.x[turning] == x0[turning]).all() and (cell.v[turning] == 0).all()
    cell.set_disk_omega(-0.52)
    x0 = cell.x.copy()
    cell.step(1)
    dphi = np.arctan2(cell.x[turning, 1], cell.x[turning, 0]) - np.arctan2(x0[turning, 1], x0[turning, 0])
    np.testing.assert_allclose(dphi, -0.52 * cell.dt, rtol=1e-9)
    np.testing.assert_allclose(cell.v[turning, 0], 0.52 * cell.x[turning, 1], rtol=1e-12)
    assert cell.disk_angle == pytest.approx(angle - 0.52 * cell.dt, rel=1e-12)


def test_a_resort_moves_the_arrays_and_says_so(cell):
    version, x_addr = cell.layout_version, cell.x.ctypes.data
    for _ in range(300):  # a re-sort comes every 20 neighbour-list rebuilds: ~500 steps here
        cell.step(10)
        if cell.layout_version != version:
            break
    assert cell.layout_version == version + 1
    assert cell.x.ctypes.data != x_addr  # the property gives a view of the new arrays
    p = cell.particles()  # copies in id order
    assert (p["id"] == np.arange(cell.size)).all()
    assert p["x"].flags.owndata
