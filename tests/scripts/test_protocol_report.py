"""Tests of scripts/protocol_report.py: its statistics helpers against hand
results, and a run on a small synthetic archive (partial data, sibling
archives absent, RESULTS.md splicing).

    /usr/bin/python3 -m pytest tests/scripts/test_protocol_report.py
"""
import gzip
import importlib.util
import json
import math
import os
import random

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "protocol_report.py")


def load():
    spec = importlib.util.spec_from_file_location("protocol_report", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


pr = load()


# -- helpers -----------------------------------------------------------------

def test_pool_runs_max_of_block_and_between():
    # blocks: sqrt(0.1^2*3)/3 = 0.0577; between: sd([1,2,3])/sqrt(3) = 0.577
    m, e, n = pr.pool_runs([1.0, 2.0, 3.0], [0.1, 0.1, 0.1])
    assert n == 3 and m == pytest.approx(2.0) and e == pytest.approx(1.0 / math.sqrt(3))
    m, e, n = pr.pool_runs([1.0, 1.01], [0.5, 0.5])
    assert e == pytest.approx(math.sqrt(0.5) / 2)
    m, e, n = pr.pool_runs([2.0], [0.3])
    assert (m, e, n) == (2.0, 0.3, 1)
    m, e, n = pr.pool_runs([None, float("nan")], [1, 1])
    assert n == 0 and math.isnan(m)


def test_weighted_line_fit_matches_numpy():
    rng = np.random.default_rng(3)
    x = np.linspace(0, 1, 7)
    err = 0.05 + 0.05 * x
    y = 1.0 - 0.4 * x + rng.normal(0, 1, x.size) * err
    f = pr.weighted_line_fit(x, y, err)
    (c1, c0), cov = np.polyfit(x, y, 1, w=1 / err, cov="unscaled")
    scale = max(1.0, f["chi2"] / f["dof"])
    assert f["ok"] and f["c1"] == pytest.approx(c1) and f["c0"] == pytest.approx(c0)
    assert f["c1_err"] == pytest.approx(math.sqrt(cov[0, 0] * scale))
    assert f["c0_err"] == pytest.approx(math.sqrt(cov[1, 1] * scale))
    # exact line: zero chi2, unscaled errors
    f = pr.weighted_line_fit([0, 1, 2], [1, 3, 5], [1, 1, 1])
    assert f["c1"] == pytest.approx(2) and f["chi2"] == pytest.approx(0) and f["scale"] == 1.0
    assert f["c1_err"] == pytest.approx(math.sqrt(3 / 6))
    assert not pr.weighted_line_fit([0.5], [1], [1])["ok"]
    assert not pr.weighted_line_fit([0.5, 0.5], [1, 2], [1, 1])["ok"]


def test_ratio_and_verdicts():
    q, e = pr.ratio_minus_one(1.2, 0.012, 1.0, 0.01)
    assert q == pytest.approx(0.2) and e == pytest.approx(1.2 * math.sqrt(2) * 0.01)
    assert math.isnan(pr.ratio_minus_one(1.0, 0.1, None, 0.1)[0])
    assert pr.coefficient_verdict(0.15, 0.01, 0.14)[0] == "yes"
    assert pr.coefficient_verdict(0.165, 0.01, 0.14)[0] == "not resolved"
    assert pr.coefficient_verdict(0.20, 0.01, 0.14)[0] == "no"
    assert pr.coefficient_verdict(None, 0.01, 0.14)[0] == pr.NO_DATA
    assert pr.sign_verdict(-0.3, 0.1, -1)[0] == "yes"
    assert pr.sign_verdict(0.3, 0.1, -1)[0] == "no"
    assert pr.sign_verdict(-0.1, 0.1, -1)[0] == "not resolved"


def test_fenistein():
    rc, e = pr.fenistein_rc(0.020, 0.0001, 0.0476)
    h = 0.020 / 0.0476
    assert rc == pytest.approx(0.0476 * (1 - h ** 2.5))
    assert e == pytest.approx(2.5 * h ** 1.5 * 0.0001)


def test_steady_lambda():
    rng = np.random.default_rng(1)
    lam = np.arange(0, 100, 2.5)
    # relaxes with a 5-rad scale onto 1.0, noise 0.01: steady once the transient < ~0.01
    series = [(lam, 1.0 + 0.5 * np.exp(-lam / 5.0) + rng.normal(0, 0.01, lam.size)) for _ in range(3)]
    r = pr.steady_lambda(series)
    assert r["n_runs"] == 3 and r["plateau"] == pytest.approx(1.0, abs=0.01)
    assert 10.0 <= r["lambda"] <= 40.0
    # already steady
    r = pr.steady_lambda([(lam, 2.0 + rng.normal(0, 0.01, lam.size))])
    assert r["lambda"] <= 10.0
    # a steady drift never settles: the last running mean misses the plateau mean or it is late
    r = pr.steady_lambda([(lam, lam * 0.01)])
    assert math.isnan(r["lambda"]) or r["lambda"] >= 80
    # too little data
    assert math.isnan(pr.steady_lambda([(lam[:5], lam[:5])])["lambda"])


def test_block_se_by_height():
    z = [1e-3] * 5 + [2e-3] * 5
    v = [1, 2, 3, 4, 5, 1, 1, 1, 1, 100]
    ok = [1, 1, 1, 1, 1, 1, 1, 1, 1, 0]
    se = pr.block_se_by_height(z, v, ok)
    assert se[round(1e-3, 7)][1] == pytest.approx(np.std([1, 2, 3, 4, 5], ddof=1) / math.sqrt(5))
    assert se[round(2e-3, 7)][1] == pytest.approx(0.0)  # invalid block dropped


# -- a synthetic archive ------------------------------------------------------

W0, RS, OMEGA = 0.009, 0.0476, 0.52


def band(z, X):
    W = W0 * (1 + 0.2 * 4 * X * (1 - X)) * (0.6 + 0.4 * min(z / 0.016, 1.2))
    Rc = RS - 0.006 * min(z / 0.016, 1.2) - 0.0008 * 4 * X * (1 - X)
    return Rc, W


def write_csv(path, header, rows, gz=False):
    text = ",".join(header) + "\n" + "\n".join(",".join("%.10g" % v for v in r) for r in rows) + "\n"
    if gz:
        with gzip.open(path, "wt") as f:
            f.write(text)
    else:
        with open(path, "w") as f:
            f.write(text)


def make_run(root, case, X, seed, fields=True, evolution=True):
    name = "%s_X%g_s%d" % (case, X, seed)
    d = os.path.join(root, "cases", name)
    os.makedirs(d)
    rnd = random.Random(hash((case, X, seed)) & 0xFFFF)
    H = 0.0207 + 0.002 * X
    Rc, W = band(0.016, X)
    W *= 1 + 0.01 * rnd.gauss(0, 1)
    mu = 0.14 + 0.18 * X * X + 0.002 * rnd.gauss(0, 1)
    dz, dr = -0.0021, -0.0008
    blocks = {"W": {"mean": W, "err": 1e-4}, "R_c": {"mean": Rc, "err": 3e-4}, "mu": {"mean": mu, "err": 3e-3}}
    for k, v in (("mean_r_A", 0.0508), ("mean_r_B", 0.0516), ("mean_z_A", 0.0094), ("mean_z_B", 0.0115),
                 ("r_A_minus_r_B", dr), ("z_A_minus_z_B", dz)):
        pure = (X == 0 and ("B" in k)) or (X == 1 and ("A" in k))
        blocks[k] = {"mean": None if pure else v, "err": None if pure else 2e-5}
    res = {"sample": {"X": X, "case": case, "seed": seed}, "cell": {"omega": OMEGA, "split_radius": RS},
           "filling_height": H, "final_state_digest": "%016x" % rnd.getrandbits(64),
           "shear_band": {"z_top": 0.016, "W": W, "W_block_err": 1e-4, "W_err": 3e-5, "R_c": Rc,
                          "R_c_block_err": 3e-4, "R_c_err": 1.5e-5, "valid": True},
           "friction": {"mu": mu, "mu_block_err": 3e-3, "mu_err": 8e-4}, "blocks": blocks}
    with open(os.path.join(d, "results.json"), "w") as f:
        json.dump(res, f)
    zs = [0.0005 + 0.001 * i for i in range(29)]
    prof, bprof = [], []
    for z in zs:
        rc, w = band(z, X)
        valid = 1 if 0.006 < z < H - 0.001 else 0
        prof.append([z, rc, 2e-5, w, 4e-5, 0.9999, valid] if z < H + 0.002 else [z] + [float("nan")] * 5 + [0])
        for b in range(5):
            bprof.append([b, z, rc + 3e-4 * rnd.gauss(0, 1), 3e-5, w * (1 + 0.02 * rnd.gauss(0, 1)), 5e-5, 0.999,
                          valid])
    write_csv(os.path.join(d, "profile.csv"), ["z[m]", "R_c[m]", "R_c_err[m]", "W[m]", "W_err[m]", "r2", "valid"],
              prof)
    write_csv(os.path.join(d, "block_profiles.csv"),
              ["window", "z[m]", "R_c[m]", "R_c_err[m]", "W[m]", "W_err[m]", "r2", "valid"], bprof)
    if evolution:
        rows = []
        for k in range(40):
            lb = 2.5 * k
            tr = math.exp(-lb / 6.0)
            rows.append([lb, lb + 2.5, 10, 0.016, 0, W * (1 + 0.3 * tr + 0.03 * rnd.gauss(0, 1)), 2e-4,
                         Rc + 0.002 * tr + 3e-4 * rnd.gauss(0, 1), 1e-4, 0.99, 1, mu * (1 + 0.2 * tr), 3e-3, 70,
                         0.0508, 0.0094 + 0.0015 * tr, 0.0516, 0.0115 - 0.0005 * tr])
        write_csv(os.path.join(d, "evolution.csv"),
                  ["lambda_begin[rad]", "lambda_end[rad]", "samples", "z_top[m]", "z_top_fallback", "W[m]", "W_err[m]",
                   "R_c[m]", "R_c_err[m]", "r2", "band_valid", "mu", "mu_err", "mu_n_points", "mean_r_A[m]",
                   "mean_z_A[m]", "mean_r_B[m]", "mean_z_B[m]"], rows)
    if fields:
        rows = []
        for iz in range(24):
            z = 0.0005 + 0.001 * iz
            rc, w = band(z, X)
            for ir in range(62):
                r = 0.0143 + 0.001 * ir
                rho = 600.0 if z < H else 0.0
                om = OMEGA * (0.5 - 0.5 * math.erf((r - rc) / w))
                g = math.exp(-((r - rc) / w) ** 2)
                rows.append([r, z, rho, om, g, 50.0, 10.0, 0.3, 0.3, 0])
        write_csv(os.path.join(d, "fields.csv.gz"),
                  ["r[m]", "z[m]", "density[kg/m^3]", "omega[rad/s]", "gamma_dot[1/s]", "P[Pa]", "tau[Pa]",
                   "volume_fraction_A[-]", "volume_fraction_B[-]", "friction_selected[-]"], rows, gz=True)
    return name


@pytest.fixture()
def archive(tmp_path):
    root = tmp_path / "docs" / "results" / "protocol"
    root.mkdir(parents=True)
    for X in (0.0, 0.5, 1.0):
        for s in (1, 2):
            make_run(str(root), "real", X, s, fields=(s == 1 and X != 1.0), evolution=not (X == 1.0 and s == 2))
    make_run(str(root), "E_soft_mu_real", 0.5, 1)
    make_run(str(root), "E_soft_mu_real", 1.0, 1)
    (tmp_path / "docs" / "RESULTS.md").write_text(
        "# Results\n\nkeep me\n\n<!-- protocol-report:begin -->\nold text\n<!-- protocol-report:end -->\n\ntail\n")
    return tmp_path, root


def test_report_on_partial_archive(archive, capsys):
    tmp, root = archive
    assert pr.main([str(root)]) == 0
    err = capsys.readouterr().err
    assert "protocol-full" in err and "protocol-restitution" in err  # absent siblings: one-line warnings
    rep = (root / "report.md").read_text()
    assert "### Claims (SPEC §8)" in rep and "### All numbers" in rep
    assert pr.NO_DATA in rep  # the simplified cases without data, the absent archives
    # the real case has X = 0, 0.5, 1 with 2 seeds: mu fit rebuilt, W trend resolved
    assert "| real-case μ(X) = μ_0 + a X²: μ_0 | 0.14 |" in rep
    line = next(l for l in rep.splitlines() if l.startswith("| W at z_top grows"))
    assert "at X = 0.5" in line and line.rstrip(" |").split("|")[-1].strip().startswith("yes")
    for name in ("omega_maps", "omega_profiles_X0.5", "strain_rate_X0.5", "band_vs_height", "width_vs_height",
                 "W_Rc_real", "W_Rc_cases", "mu", "segregation", "steady_state", "steady_state_cases"):
        for ext in ("png", "pdf"):
            assert (root / "figures" / (name + "." + ext)).stat().st_size > 0, name
    assert not (root / "figures" / "wedge_vs_full.png").exists()
    md = (tmp / "docs" / "RESULTS.md").read_text()
    assert md.startswith("# Results\n\nkeep me\n\n<!-- protocol-report:begin -->\n")
    assert md.endswith("<!-- protocol-report:end -->\n\ntail\n")
    assert "old text" not in md and "### Claims (SPEC §8)" in md
    assert "(results/protocol/figures/mu.png)" in md and "(figures/mu.png)" in rep


def test_sibling_archives_and_no_markers(archive):
    tmp, root = archive
    full = tmp / "docs" / "results" / "protocol-full"
    rest = tmp / "docs" / "results" / "protocol-restitution"
    full.mkdir()
    rest.mkdir()
    for X in (0.5, 0.0):
        make_run(str(full), "real", X, 1, fields=False)
    make_run(str(full), "real", 0.0, 2, fields=False)  # a second full-cell seed at X = 0 only
    for X in (0.0, 0.5, 1.0):
        make_run(str(rest), "real", X, 1, fields=False, evolution=False)
    (tmp / "docs" / "RESULTS.md").write_text("no markers here\n")
    assert pr.main([str(root), "--no-figures"]) == 0
    rep = (root / "report.md").read_text()
    assert "**X = 0.5** (wedge: 2 seeds; full cell: 1 seed)" in rep and "faithful within 2 combined σ" in rep
    assert "**X = 0** (wedge: 2 seeds; full cell: 2 seeds)" in rep
    # The full cell's seeds are pooled as an ensemble (pool_runs), without the
    # wedge's realisation floor.
    runs = pr.Archive.load(str(full), "full-cell").runs("real", 0.0)
    assert [r.seed for r in runs] == [1, 2]
    m, e, n = pr.full_cell_main(runs, "W")
    w = [r.value("shear_band.W")[0] for r in runs]
    assert n == 2 and abs(m - sum(w) / 2) < 1e-12 and e > 0
    assert pr.f_mm(m, e) in rep  # the last column: the full cell's main window
    assert "closer to the paper's μ(X)" in rep
    assert (tmp / "docs" / "RESULTS.md").read_text() == "no markers here\n"


def test_garbage_is_an_error(tmp_path):
    (tmp_path / "study_results.json").write_text("{not json")
    assert pr.main([str(tmp_path), "--no-figures"]) == 1
    assert pr.main([str(tmp_path / "absent"), "--no-figures"]) == 1


def test_empty_archive_does_not_crash(tmp_path):
    (tmp_path / "cases").mkdir()
    assert pr.main([str(tmp_path)]) == 0
    assert pr.NO_DATA in (tmp_path / "report.md").read_text()
