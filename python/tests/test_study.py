"""shearzone.Study against a tiny three-case study made by the CLI (conftest.tiny_study)."""
import numpy as np
import pytest

import shearzone as sz


@pytest.fixture(scope="module")
def study(tiny_study):
    return sz.Study(tiny_study)


def test_table_is_one_row_per_case_with_units(study):
    t = study.table
    assert list(t["name"]) == ["real_X0", "real_X0.5", "real_X1"]
    assert list(t["index"]) == [0, 1, 2]
    assert list(t["X"]) == [0, 0.5, 1]
    assert (t["status"] == "finished").all()
    assert t.attrs["units"]["W"] == "m" and t.attrs["units"]["mu"] == ""
    assert list(t["N_B"]) [0] == 0 and list(t["N_A"])[2] == 0
    assert study.names == list(t["name"])


def test_each_case_is_a_run_with_the_tables_numbers(study):
    t = study.table
    for k, row in t.iterrows():
        run = study.run(row["name"])
        assert run.path == study.run(int(row["index"])).path
        assert run.digest == row["final_state_digest"]
        # The table's numbers are the runs' (written in the shortest form that reads back exactly).
        assert row["W"] == run.results["shear_band"]["W"]
        assert row["mu"] == run.results["friction"]["mu"]
        assert row["H"] == run.results["filling_height"]
    assert study.run_at("real", 0.5).path == study.run("real_X0.5").path
    assert study.run_at("real", 0.25) is None
    with pytest.raises(KeyError):
        study.run("E_soft_mu_real_X0")


def test_fits_and_series(study):
    f = study.fits
    assert list(f["case"]) == ["real"] and list(f["model"]) == ["mu = mu_0 + a X^2"]
    x, mu, err = study.series("real", "friction", "mu")
    t = study.table
    np.testing.assert_array_equal(x, t["X"])
    np.testing.assert_array_equal(mu, t["mu"])  # one seed: the values themselves
    np.testing.assert_array_equal(err, t["mu_err"])
    assert study.cases() == ["real"]


def test_not_a_study(tmp_path):
    with pytest.raises(FileNotFoundError, match="study_results.json"):
        sz.Study(tmp_path)
