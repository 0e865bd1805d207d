"""shearzone.Run against a tiny run made by the CLI (conftest.tiny_run)."""
import shutil

import numpy as np
import pytest

import shearzone as sz


@pytest.fixture(scope="module")
def run(tiny_run):
    return sz.Run(tiny_run)


def test_config_and_results(run):
    # tiny.toml's values, resolved to SI.
    assert run.config["cell"]["outer_radius"] == 0.03
    assert run.config["cell"]["wedge_angle"] == 90.0
    assert run.config["sample"]["seed"] == 5
    assert run.config["run"]["lambda_end"] == 0.4
    assert run.results["sample"] == {"X": 0.0, "case": "real", "seed": 5}
    assert len(run.digest) == 16 and int(run.digest, 16) >= 0
    assert run.finished


def test_timeseries_columns_units_and_end(run):
    ts = run.timeseries
    assert list(ts.columns) == ["t", "lambda", "kinetic_energy", "contacts", "max_overlap_over_d", "torque_disk",
                                "mean_r_A", "mean_z_A", "mean_r_B", "mean_z_B"]
    assert ts.attrs["units"]["t"] == "s" and ts.attrs["units"]["torque_disk"] == "N m"
    assert ts.attrs["units"]["contacts"] == ""
    # Rows every 0.05 rad of shear (settling rows at lambda = 0) up to the end.
    lam = ts["lambda"].to_numpy()
    assert lam[0] == 0 and (np.diff(lam) >= 0).all()
    assert run.results["lambda_end"] - 0.05 < lam[-1] <= run.results["lambda_end"]
    assert ts["mean_r_B"].isna().all()  # X = 0: no B particles, written as nan


def test_profile_and_segregation(run):
    prof = run.profile
    assert list(prof.columns) == ["z", "R_c", "R_c_err", "W", "W_err", "r2", "valid"]
    assert prof.attrs["units"]["W"] == "m" and prof.attrs["units"]["r2"] == ""
    seg = run.segregation
    assert set(seg["axis"]) == {"r", "z"}
    for axis in "rz":  # each axis's histogram is a probability
        assert seg.loc[seg["axis"] == axis, "p_A"].sum() == pytest.approx(1.0, abs=1e-9)
    assert (seg["p_B"] == 0).all()


def test_fields_are_grids_with_units_and_match_the_csv(run):
    f = run.fields
    assert f.shape == (f.z.size, f.r.size) and f.shape == (28, 25)  # 1 mm grid over the tiny cell
    assert f["omega"].shape == f.shape
    assert f.units["omega"] == "rad/s" and f.units["P"] == "Pa" and f.units["density"] == "kg/m^3"
    assert f.meta["samples"] == 5 and f.meta["kernel"] == "gauss"
    # fields.h5 (full precision) against fields.csv (10 significant digits).
    c = sz.Fields.from_csv(run.file("fields.csv"))
    np.testing.assert_allclose(c.r, f.r, rtol=1e-9)
    np.testing.assert_allclose(c.z, f.z, rtol=1e-9)
    assert sorted(c.names) == sorted(f.names)
    for name in ("omega", "gamma_dot", "P", "tau", "volume_fraction_A"):
        np.testing.assert_allclose(c[name], f[name], rtol=1e-9, atol=0, equal_nan=True)
    # Rigid co-rotation near the axis at the floor: omega ~ omega_o there.
    assert f["omega"][0, 0] == pytest.approx(run.results["cell"]["omega"], rel=0.05)


def test_snapshots_positions_velocities_species(run):
    snaps = run.snapshots
    assert len(snaps) == 2  # every 0.2 rad up to 0.4
    last = snaps[-1]
    n = run.results["particles"]["total"]
    assert last.positions.shape == (n, 3) and last.velocities.shape == (n, 3)
    assert last.angular_velocities.shape == (n, 3)
    assert sorted(last.ids) == list(range(n))
    assert (last.species == 0).all()  # X = 0
    assert last.lambda_ == pytest.approx(run.results["lambda_end"], rel=1e-12)
    assert last.time == snaps.times[-1]
    r = np.hypot(last.positions[:, 0], last.positions[:, 1])
    assert r.max() < 0.03 and last.positions[:, 2].min() > 0
    # Glued particles: the turning ones move with the disk, v = omega x r exactly; the still ones not at all.
    rot, still = last.fixed == 1, last.fixed == 2
    assert rot.sum() == run.results["particles"]["glued_rotating"]
    assert still.sum() == run.results["particles"]["glued_still"]
    w0 = run.results["cell"]["omega"]
    x = last.positions[rot]
    np.testing.assert_allclose(last.velocities[rot], np.c_[-w0 * x[:, 1], w0 * x[:, 0], 0 * x[:, 0]],
                               rtol=1e-12, atol=1e-15)
    assert (last.velocities[still] == 0).all()


def test_a_pvtu_snapshot_reads_as_its_pieces_concatenated(run, tmp_path):
    # A run on several MPI ranks lists snap_N.pvtu, whose pieces hold slices of
    # the particles in order (docs/mpi.md); here one .vtu serves as both pieces.
    one = run.snapshots[-1]
    shutil.copy(one.path, tmp_path / "p0.vtu")
    shutil.copy(one.path, tmp_path / "p1.vtu")
    (tmp_path / "s.pvtu").write_text('<?xml version="1.0"?>\n<VTKFile type="PUnstructuredGrid" version="1.0">'
                                     '<PUnstructuredGrid GhostLevel="0"><Piece Source="p0.vtu"/>'
                                     '<Piece Source="p1.vtu"/></PUnstructuredGrid></VTKFile>\n')
    two = sz.Snapshot(str(tmp_path / "s.pvtu"))
    n = len(one)
    assert len(two) == 2 * n
    np.testing.assert_array_equal(two.positions[:n], one.positions)
    np.testing.assert_array_equal(two.positions[n:], one.positions)
    np.testing.assert_array_equal(two.ids, np.r_[one.ids, one.ids])
    assert two.time == one.time and two.lambda_ == one.lambda_


def test_samples(run):
    assert len(run.samples) == run.results["analysis"]["samples"]
    s = run.samples[0]
    lo, hi = run.results["analysis"]["lambda_window"]
    assert lo <= s.lambda_ <= hi
    c = s.contacts()
    assert c["force"].shape == (c["i"].size, 3) and c["b"].shape == (c["i"].size, 3)
    assert (c["j"] == -1).any() and (c["j"] >= 0).any()  # wall and pair contacts
    assert s.particles()["x"].shape == (run.results["particles"]["total"], 3)


def test_reading_is_lazy_and_missing_files_say_so(run, tmp_path):
    d = tmp_path / "partial"
    shutil.copytree(run.path, d, ignore=shutil.ignore_patterns("profile.csv", "samples", "checkpoints"))
    (d / "timeseries.csv").write_text("not,a\ntable")  # broken: only reading it may fail
    r = sz.Run(d)
    assert r._cache == {} and "fields" not in r.__dict__  # nothing read yet
    assert r.results["final_state_digest"] == run.digest
    assert not r.has("profile.csv")
    with pytest.raises(sz.MissingOutput, match="has no profile.csv"):
        r.profile
    f = r.fields
    assert f._cache == {}  # the grid's axes only; each field on first use
    f["omega"]
    assert list(f._cache) == ["omega"]
    with pytest.raises(FileNotFoundError):
        sz.Run(tmp_path / "nope")


def test_an_added_output_is_one_line(run, tmp_path):
    # How a new table joins Run: one _Table line (here a made-up extra.csv
    # that no run writes, so the tiny run itself lacks it).
    from shearzone._run import _Table

    class RunWithExtra(sz.Run):
        extra = _Table("extra.csv")

    d = tmp_path / "with_extra"
    shutil.copytree(run.path, d, ignore=shutil.ignore_patterns("samples", "checkpoints", "snapshots*"))
    (d / "extra.csv").write_text("lambda[rad],W[m]\n0.1,0.002\n0.2,nan\n")
    ex = RunWithExtra(d).extra
    assert list(ex["W"].isna()) == [False, True] and ex.attrs["units"] == {"lambda": "rad", "W": "m"}
    with pytest.raises(sz.MissingOutput, match="has no extra.csv"):
        RunWithExtra(run.path).extra


def test_evolution_columns_and_units(run):
    # The tiny run (lambda 0.4) is shorter than one 2.5-rad evolution window
    # (analysis.evolution_interval's default), so the table has its header only.
    ev = run.evolution
    assert list(ev.columns)[:6] == ["lambda_begin", "lambda_end", "samples", "z_top", "z_top_fallback", "W"]
    assert ev.attrs["units"]["W"] == "m" and ev.attrs["units"]["lambda_begin"] == "rad"
    assert len(ev) == 0
