#!/usr/bin/python3
"""Figures and claim tables of the protocol study (SPEC §6-8).

    /usr/bin/python3 scripts/protocol_report.py ARCHIVE_DIR [--no-figures]

ARCHIVE_DIR is a study archive (docs/results/protocol): study_results.json
(written by 'shearzone study ... --collect') and cases/NAME/ with each run's
results.json, profile.csv, block_profiles.csv, evolution.csv, fields.csv.gz.
The sibling archives ARCHIVE_DIR/../protocol-full (full 360-degree cell),
ARCHIVE_DIR/../protocol-wedge40 (the wedge through the full cell's window) and
ARCHIVE_DIR/../protocol-restitution (A_n calibrated to e = 0.7) are used when
present.

Writes ARCHIVE_DIR/figures/<name>.png (200 dpi) and .pdf:

    omega_maps            omega/omega_o over (r, z), real case seed 1, every X (paper Fig. 4a)
    omega_profiles_X0.5   omega(r)/omega_o at four heights with the erf fits (Fig. 4b)
    strain_rate_X0.5      gamma_dot(r, z) with R_c(z) and R_c +- W (Fig. 5a)
    band_vs_height        R_c and R_c +- W against z, X = 0, 0.5, 1, seeds pooled (Fig. 5b)
    width_vs_height       W/W_top against z/H and R_c/R_s against z/R_s (Fig. 5c, d)
    W_Rc_real             W and R_c at z_top against X, real case (Fig. 6)
    W_Rc_cases            the same for the simplified cases (Fig. 7)
    mu                    mu(X) for all cases with the fits (Fig. 8)
    segregation           mean r, z of A and B and their differences against X
    steady_state          W, R_c, mu, mean r and z of A, B against lambda, real case
    steady_state_cases    the same for the simplified cases
    wedge_vs_full         wedge seeds against the full cell per evolution window

and ARCHIVE_DIR/report.md (the claims of SPEC §8 with verdicts, the wedge
against the full cell, the A_n choice, all numbers). The same Markdown
replaces the text between the lines '<!-- protocol-report:begin -->' and
'<!-- protocol-report:end -->' of ARCHIVE_DIR/../../RESULTS.md when that file
has both (figure links are made relative to each file); otherwise that file is
left alone.

Error bars: the ensemble 'err' of study_results.json (docs/analysis.md,
"Error bars"); for profiles, the block scatter per height (s/sqrt(B) per run,
seeds pooled the same way); for evolution windows, the fit errors of each
window. Anything missing (a case, a file, an archive) is skipped with a
one-line warning on stderr and a "not resolved (no data)" verdict. Exit status
0, or 1 when ARCHIVE_DIR or its study_results.json is unreadable.
"""
import argparse
import csv
import gzip
import json
import math
import os
import sys
import traceback

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

# The case labels and styles are the package's, so a case looks the same in
# every figure shearzone draws (python/shearzone/plot.py).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "python"))
from shearzone.plot import CASE_LABEL, CASE_STYLE  # noqa: E402

PROG = "protocol_report"
NAN = float("nan")
NO_DATA = "not resolved (no data)"
MARK_BEGIN = "<!-- protocol-report:begin -->"
MARK_END = "<!-- protocol-report:end -->"

# The paper's numbers (SPEC §8).
PAPER_MU0, PAPER_A = 0.14, 0.18
PAPER_DW_MAX = 0.22          # W(0.5)/W(0) - 1
PAPER_DRC_MIN = -0.02        # R_c moves inward by up to 2 %
PAPER_DZ = -1.2e-3           # z_A - z_B [m]
PAPER_DR = -0.4e-3           # r_A - r_B [m]
PAPER_SETTLE = (20.0, 30.0)  # lambda of the steady band [rad]
MEAN_DIAMETER = 2.75e-3      # (d_A + d_B)/2, for "less than a particle diameter"

CASES = ("real", "E_soft_mu_real", "E_hard_mu_real", "E_real_mu_soft", "E_real_mu_hard")
SIMPLIFIED = CASES[1:]
E_FIXED = ("E_soft_mu_real", "E_hard_mu_real")
MU_FIXED = ("E_real_mu_soft", "E_real_mu_hard")
DEFAULT_X = (0.0, 0.05, 0.25, 0.5, 0.75, 0.85, 1.0)
MIXED_X = (0.05, 0.25, 0.5, 0.75, 0.85)
X_COLOR = {0.0: "tab:blue", 0.05: "tab:cyan", 0.25: "tab:green", 0.5: "k",
           0.75: "tab:orange", 0.85: "tab:brown", 1.0: "tab:red"}
X_MARKER = {0.0: "o", 0.5: "D", 1.0: "^"}
# Runs reused by identical models (study reuse_identical), for archives
# without study_results.json.
REUSE = {("E_soft_mu_real", 0.0): "real", ("E_real_mu_soft", 0.0): "real",
         ("E_hard_mu_real", 1.0): "real", ("E_real_mu_hard", 1.0): "real"}
# Ensemble quantities: name -> (value key, block-error key, fit-error key) in results.json.
ENSEMBLE_Q = {
    "W": ("shear_band.W", "shear_band.W_block_err", "shear_band.W_err"),
    "R_c": ("shear_band.R_c", "shear_band.R_c_block_err", "shear_band.R_c_err"),
    "mu": ("friction.mu", "friction.mu_block_err", "friction.mu_err"),
    "r_A_minus_r_B": ("blocks.r_A_minus_r_B.mean", "blocks.r_A_minus_r_B.err", None),
    "z_A_minus_z_B": ("blocks.z_A_minus_z_B.mean", "blocks.z_A_minus_z_B.err", None),
    "mean_r_A": ("blocks.mean_r_A.mean", "blocks.mean_r_A.err", None),
    "mean_z_A": ("blocks.mean_z_A.mean", "blocks.mean_z_A.err", None),
    "mean_r_B": ("blocks.mean_r_B.mean", "blocks.mean_r_B.err", None),
    "mean_z_B": ("blocks.mean_z_B.mean", "blocks.mean_z_B.err", None),
    "H": ("filling_height", None, None),
}


# ---------------------------------------------------------------------------
# Statistics helpers (pure functions)
# ---------------------------------------------------------------------------

def fnum(x):
    """float(x) when x is a finite number, else NaN (None, strings, inf)."""
    try:
        v = float(x)
    except (TypeError, ValueError):
        return NAN
    return v if math.isfinite(v) else NAN


def isfin(*xs):
    """True when every argument is a finite number."""
    return all(math.isfinite(fnum(x)) for x in xs)


def mean_se(values):
    """Mean and standard error of the finite values: m = sum(v)/n,
    se = s/sqrt(n) with s the sample standard deviation (ddof = 1).
    Returns (m, se, n); se is NaN for n < 2, m is NaN for n = 0."""
    v = np.asarray([fnum(x) for x in values], dtype=float)
    v = v[np.isfinite(v)]
    n = int(v.size)
    if n == 0:
        return NAN, NAN, 0
    if n == 1:
        return float(v[0]), NAN, 1
    return float(v.mean()), float(v.std(ddof=1) / math.sqrt(n)), n


def pool_runs(values, errs):
    """Ensemble of runs (docs/analysis.md, "Error bars"): mean of the runs'
    finite values, error = max(sqrt(sum err_j^2)/n, sd/sqrt(n)); with one run,
    or when the run scatter is undefined, the propagated error alone; when an
    error is missing, the scatter alone. Returns (mean, err, n)."""
    pairs = [(fnum(v), fnum(e)) for v, e in zip(values, errs)]
    pairs = [(v, e) for v, e in pairs if math.isfinite(v)]
    n = len(pairs)
    if n == 0:
        return NAN, NAN, 0
    vals = [p[0] for p in pairs]
    es = [p[1] for p in pairs]
    m, se_between, _ = mean_se(vals)
    e_blocks = math.sqrt(sum(e * e for e in es)) / n if all(math.isfinite(e) for e in es) else NAN
    cand = [x for x in (e_blocks, se_between) if math.isfinite(x)]
    return m, (max(cand) if cand else NAN), n


def mean_of_points(values, errs):
    """Plain average of n points with independent errors: m = sum(v)/n,
    err = sqrt(sum e^2)/n (NaN points are dropped). Returns (m, err, n)."""
    pairs = [(fnum(v), fnum(e)) for v, e in zip(values, errs)]
    pairs = [(v, e) for v, e in pairs if math.isfinite(v)]
    n = len(pairs)
    if n == 0:
        return NAN, NAN, 0
    m = sum(p[0] for p in pairs) / n
    err = math.sqrt(sum(p[1] ** 2 for p in pairs)) / n if all(math.isfinite(p[1]) for p in pairs) else NAN
    return m, err, n


def weighted_line_fit(x, y, err):
    """Straight line y = c0 + c1 x by weighted least squares, w_i = 1/err_i^2:
    S = sum w, Sx = sum w x, Sxx = sum w x^2, Sy = sum w y, Sxy = sum w x y,
    D = S Sxx - Sx^2, c1 = (S Sxy - Sx Sy)/D, c0 = (Sxx Sy - Sx Sxy)/D,
    var(c1) = S/D, var(c0) = Sxx/D, chi2 = sum w (y - c0 - c1 x)^2; both
    variances are multiplied by chi2/dof when dof = n - 2 > 0 and chi2/dof > 1.
    Points with a non-finite value or a non-positive error are dropped.
    Returns a dict {ok, c0, c0_err, c1, c1_err, chi2, dof, n, scale}."""
    pts = [(fnum(a), fnum(b), fnum(e)) for a, b, e in zip(x, y, err)]
    pts = [p for p in pts if math.isfinite(p[0]) and math.isfinite(p[1]) and math.isfinite(p[2]) and p[2] > 0]
    out = {"ok": False, "c0": NAN, "c0_err": NAN, "c1": NAN, "c1_err": NAN,
           "chi2": NAN, "dof": len(pts) - 2, "n": len(pts), "scale": 1.0}
    if len(pts) < 2:
        return out
    xa = np.array([p[0] for p in pts])
    ya = np.array([p[1] for p in pts])
    w = 1.0 / np.array([p[2] for p in pts]) ** 2
    S, Sx, Sxx = w.sum(), (w * xa).sum(), (w * xa * xa).sum()
    Sy, Sxy = (w * ya).sum(), (w * xa * ya).sum()
    D = S * Sxx - Sx * Sx
    if not D > 0 or not math.isfinite(D):
        return out
    c1 = (S * Sxy - Sx * Sy) / D
    c0 = (Sxx * Sy - Sx * Sxy) / D
    chi2 = float((w * (ya - c0 - c1 * xa) ** 2).sum())
    dof = len(pts) - 2
    scale = chi2 / dof if dof > 0 and chi2 / dof > 1 else 1.0
    out.update(ok=True, c0=float(c0), c1=float(c1), chi2=chi2, scale=scale,
               c0_err=math.sqrt(Sxx / D * scale), c1_err=math.sqrt(S / D * scale))
    return out


def ratio_minus_one(a, ea, b, eb):
    """q = a/b - 1 with the first-order error of independent a, b:
    sigma_q = |a/b| sqrt((ea/a)^2 + (eb/b)^2). Returns (q, sigma_q)."""
    a, ea, b, eb = fnum(a), fnum(ea), fnum(b), fnum(eb)
    if not (math.isfinite(a) and math.isfinite(b)) or b == 0:
        return NAN, NAN
    r = a / b
    if a == 0:
        return r - 1.0, abs(ea / b) if math.isfinite(ea) else NAN
    return r - 1.0, abs(r) * math.sqrt((ea / a) ** 2 + (eb / b) ** 2)


def ratio(a, ea, b, eb):
    """a/b with the first-order error |a/b| sqrt((ea/a)^2 + (eb/b)^2)."""
    q, e = ratio_minus_one(a, ea, b, eb)
    return q + 1.0, e


def difference(a, ea, b, eb):
    """a - b with the combined error sqrt(ea^2 + eb^2) (independent)."""
    return fnum(a) - fnum(b), math.hypot(fnum(ea), fnum(eb))


def n_sigma(value, err, ref=0.0):
    """(value - ref)/err, NaN when the error is not positive and finite."""
    value, err = fnum(value), fnum(err)
    if not (math.isfinite(value) and math.isfinite(err)) or err <= 0:
        return NAN
    return (value - ref) / err


def coefficient_verdict(ours, err, paper):
    """Agreement with a paper number: 'yes' if |ours - paper| <= 2 err,
    'no' if > 3 err, else 'not resolved'. Returns (verdict, |ours - paper|/err)."""
    s = n_sigma(ours, err, paper)
    if not math.isfinite(s):
        return NO_DATA, NAN
    s = abs(s)
    return ("yes" if s <= 2 else "no" if s > 3 else "not resolved"), s


def sign_verdict(value, err, want):
    """Sign of a slope: with t = value/err, 'yes' if want*t >= 2, 'no' if
    want*t <= -2, else 'not resolved' (want = +1 or -1). Returns (verdict, t)."""
    t = n_sigma(value, err)
    if not math.isfinite(t):
        return NO_DATA, NAN
    return ("yes" if want * t >= 2 else "no" if want * t <= -2 else "not resolved"), t


def steady_lambda(series, plateau_from=80.0, run=4, nsig=2.0):
    """Start of the steady state of one quantity from evolution windows.

    series: list over runs (seeds) of (lambda_begin array, value array).
    The seeds' windows are pooled by lambda_begin. Plateau P = mean of every
    finite window value with lambda_begin >= plateau_from, error
    se_P = s/sqrt(n). The windows before the plateau are cut into
    non-overlapping segments of `run` consecutive windows (10 rad for 2.5-rad
    windows; disjoint segments are independent tests, where overlapping running
    means would multiply the chance of a false alarm). Segment k has the mean
    m_k of its values (all seeds) with se_k = s/sqrt(n); it is steady when
    |m_k - P| <= nsig * sqrt(se_k^2 + se_P^2). The result is lambda_begin of
    the first segment from which it and every later segment are steady (a
    segment with fewer than two values counts as not steady), or the
    plateau's start when the last segment is not. Returns {lambda, plateau, plateau_err, n_runs, last} with
    lambda NaN when no such window exists or the data are too few; 'last'
    is the lambda_begin of the last segment evaluated."""
    out = {"lambda": NAN, "plateau": NAN, "plateau_err": NAN, "n_runs": 0, "last": NAN}
    by_lam = {}
    n_runs = 0
    for lam, val in series:
        lam = np.asarray(lam, dtype=float)
        val = np.asarray(val, dtype=float)
        used = False
        for l, v in zip(lam, val):
            if math.isfinite(l):
                by_lam.setdefault(round(float(l), 6), []).append(float(v))
                used = used or math.isfinite(v)
        n_runs += used
    out["n_runs"] = n_runs
    grid = sorted(by_lam)
    plat = [v for l in grid if l >= plateau_from - 1e-9 for v in by_lam[l]]
    P, seP, nP = mean_se(plat)
    out["plateau"], out["plateau_err"] = P, seP
    if nP < 2 or len(grid) < run:
        return out
    pre = [l for l in grid if l < plateau_from - 1e-9]
    starts = list(range(0, len(pre) - run + 1, run))
    if not starts:
        return out
    ok = []
    for k in starts:
        vals = [v for l in pre[k:k + run] for v in by_lam[l]]
        m, se, n = mean_se(vals)
        ok.append(n >= 2 and abs(m - P) <= nsig * math.sqrt(se * se + seP * seP))
    out["last"] = pre[starts[-1]]
    if not ok[-1]:
        out["lambda"] = plateau_from
        return out
    j = len(ok) - 1
    while j > 0 and ok[j - 1]:
        j -= 1
    out["lambda"] = pre[starts[j]]
    return out


def fenistein_rc(H, eH, Rs):
    """Surface centre of the band for shallow layers (Fenistein & van Hecke
    2004): 1 - R_c/R_s = (H/R_s)^(5/2), so R_c = R_s (1 - (H/R_s)^(5/2)),
    with sigma_R_c = (5/2) (H/R_s)^(3/2) sigma_H. Returns (R_c, sigma)."""
    H, eH, Rs = fnum(H), fnum(eH), fnum(Rs)
    if not (math.isfinite(H) and math.isfinite(Rs)) or Rs <= 0:
        return NAN, NAN
    h = H / Rs
    return Rs * (1.0 - h ** 2.5), 2.5 * h ** 1.5 * (eH if math.isfinite(eH) else 0.0)


def chi2_against(values, errs, model):
    """chi^2 = sum ((v_i - model_i)/err_i)^2 over the points with finite
    value and positive error. Returns (chi2, n)."""
    c, n = 0.0, 0
    for v, e, m in zip(values, errs, model):
        s = n_sigma(v, e, m)
        if math.isfinite(s):
            c += s * s
            n += 1
    return (c if n else NAN), n


def block_se_by_height(z, values, valid):
    """Per height, the standard error s/sqrt(B) of the blocks' values that
    are finite and valid; where fewer than two blocks are valid (heights
    flagged invalid near the floor or the surface), of all finite block
    values (B >= 2, else NaN). z, values, valid: the columns of
    block_profiles.csv. Returns {round(z, 7): (mean, se, B)}."""
    good, anyv = {}, {}
    for zz, v, ok in zip(z, values, valid):
        if math.isfinite(zz) and math.isfinite(v):
            k = round(float(zz), 7)
            anyv.setdefault(k, []).append(float(v))
            if ok > 0.5:
                good.setdefault(k, []).append(float(v))
    return {k: mean_se(good[k] if len(good.get(k, ())) >= 2 else v) for k, v in anyv.items()}


# ---------------------------------------------------------------------------
# Reading the archives
# ---------------------------------------------------------------------------

_WARNED = set()


def warn(msg):
    if msg in _WARNED:
        return
    _WARNED.add(msg)
    print(PROG + ": warning: " + msg, file=sys.stderr)


def xkey(x):
    v = fnum(x)
    return round(v, 6) if math.isfinite(v) else None


def jget(d, dotted, default=None):
    cur = d
    for part in dotted.split("."):
        if not isinstance(cur, dict) or part not in cur:
            return default
        cur = cur[part]
    return cur


def find_file(path):
    """path, or its .gz sibling (or the plain file for a .gz name)."""
    for p in (path, path + ".gz", path[:-3] if path.endswith(".gz") else None):
        if p and os.path.isfile(p):
            return p
    return None


def read_table(path):
    """A CSV file (plain or gzip) as {column: float array}; the unit suffix
    of a header ('z[m]') is dropped. None (with a warning) if missing or
    unreadable."""
    p = find_file(path)
    if p is None:
        warn("missing %s" % path)
        return None
    try:
        opener = gzip.open if p.endswith(".gz") else open
        with opener(p, "rt", newline="") as f:
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError, EOFError, csv.Error) as e:
        warn("cannot read %s: %s" % (p, e))
        return None
    if not rows:
        warn("empty %s" % p)
        return None
    hdr = [h.split("[")[0].strip() for h in rows[0]]
    body = [r for r in rows[1:] if r]
    data = np.full((len(body), len(hdr)), NAN)
    for i, r in enumerate(body):
        for j, s in enumerate(r[:len(hdr)]):
            try:
                data[i, j] = float(s)
            except ValueError:
                pass
    return {h: data[:, j] for j, h in enumerate(hdr)}


def read_json(path, quiet=False):
    if not os.path.isfile(path):
        if not quiet:
            warn("missing %s" % path)
        return None
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        warn("cannot read %s: %s" % (path, e))
        return None


class Run:
    """One finished run of an archive (its directory, read lazily)."""

    def __init__(self, archive, entry):
        self.archive = archive
        self.entry = entry
        self.name = entry.get("name", "?")
        self.case = entry.get("case")
        self.X = xkey(entry.get("X"))
        self.seed = entry.get("seed")
        rel = entry.get("dir") or ("cases/" + self.name)
        self.dir = os.path.normpath(os.path.join(archive.path, rel))
        self._cache = {}
        if not os.path.isdir(self.dir):
            warn("%s: case directory %s missing" % (self.name, self.dir))

    def _get(self, key, loader):
        if key not in self._cache:
            self._cache[key] = loader()
        return self._cache[key]

    @property
    def results(self):
        return self._get("results", lambda: read_json(os.path.join(self.dir, "results.json")))

    def table(self, name):
        return self._get(name, lambda: read_table(os.path.join(self.dir, name)))

    def value(self, key, err_keys=()):
        """A results.json value of this run (the study entry as fallback)."""
        v = fnum(jget(self.results or {}, key))
        if not math.isfinite(v):
            v = fnum(jget(self.entry, key))
        e = NAN
        for k in err_keys:
            if k is None:
                continue
            e = fnum(jget(self.results or {}, k))
            if not math.isfinite(e):
                e = fnum(jget(self.entry, k))
            if math.isfinite(e):
                break
        return v, e

    @property
    def omega_o(self):
        return fnum(jget(self.results or {}, "cell.omega"))

    @property
    def split_radius(self):
        v = fnum(jget(self.results or {}, "cell.split_radius"))
        return v if math.isfinite(v) else fnum(self.entry.get("split_radius"))

    @property
    def H(self):
        v = fnum(jget(self.results or {}, "filling_height"))
        return v if math.isfinite(v) else fnum(self.entry.get("filling_height"))

    @property
    def z_top(self):
        v = fnum(jget(self.results or {}, "shear_band.z_top"))
        return v if math.isfinite(v) else fnum(jget(self.entry, "shear_band.z_top"))

    def profile(self):
        """profile.csv with block errors per height: dict of arrays z, R_c,
        W, valid, R_c_err, W_err (fit), R_c_be, W_be (block s.e.)."""
        def load():
            p = self.table("profile.csv")
            if p is None or "z" not in p:
                return None
            out = {k: p.get(k, np.full(p["z"].shape, NAN)) for k in ("z", "R_c", "W", "valid", "R_c_err", "W_err")}
            b = self.table("block_profiles.csv")
            for q in ("R_c", "W"):
                be = np.full(p["z"].shape, NAN)
                if b is not None and q in b and "z" in b:
                    se = block_se_by_height(b["z"], b[q], b.get("valid", np.ones_like(b[q])))
                    for i, zz in enumerate(out["z"]):
                        r = se.get(round(float(zz), 7))
                        if r is not None:
                            be[i] = r[1]
                out[q + "_be"] = be
            return out
        return self._get("profile+", load)

    def evolution(self):
        e = self.table("evolution.csv")
        return e if e is not None and "lambda_begin" in e else None

    def fields(self):
        """fields.csv.gz on its grid: dict r, z (1-D), and 2-D [nz, nr]
        arrays of every column, with 'mask' True where density > half the
        bulk value (median of the nonzero densities)."""
        def load():
            f = self.table("fields.csv.gz")
            if f is None or "r" not in f or "z" not in f:
                return None
            r = np.unique(f["r"][np.isfinite(f["r"])])
            z = np.unique(f["z"][np.isfinite(f["z"])])
            if r.size < 2 or z.size < 2:
                warn("%s: fields grid too small" % self.name)
                return None
            ir = np.searchsorted(r, f["r"])
            iz = np.searchsorted(z, f["z"])
            good = np.isfinite(f["r"]) & np.isfinite(f["z"])
            out = {"r": r, "z": z}
            for k, v in f.items():
                if k in ("r", "z"):
                    continue
                a = np.full((z.size, r.size), NAN)
                a[iz[good], ir[good]] = v[good]
                out[k] = a
            rho = out.get("density")
            if rho is None:
                out["mask"] = np.ones((z.size, r.size), bool)
            else:
                nz = rho[np.isfinite(rho) & (rho > 0)]
                bulk = float(np.median(nz)) if nz.size else NAN
                out["mask"] = np.isfinite(rho) & (rho > 0.5 * bulk)
            return out
        return self._get("fields", load)


class Archive:
    """A study archive: its finished runs, the ensemble per (case, X) and the fits."""

    def __init__(self, path, label):
        self.path = os.path.normpath(path)
        self.label = label
        self.study = {}
        self.runs_all = []
        self.ensemble = {}
        self.fits = {}
        self.ok = False

    @classmethod
    def load(cls, path, label, required=False):
        a = cls(path, label)
        if not os.path.isdir(path):
            if required:
                raise RuntimeError("%s is not a directory" % path)
            warn("%s archive %s absent: its sections are skipped" % (label, path))
            return None
        sr_path = os.path.join(path, "study_results.json")
        if os.path.isfile(sr_path):
            try:
                with open(sr_path) as f:
                    sr = json.load(f)
                if not isinstance(sr, dict):
                    raise ValueError("not a JSON object")
            except (OSError, ValueError) as e:
                if required:
                    raise RuntimeError("cannot read %s: %s" % (sr_path, e))
                warn("cannot read %s (%s): %s archive skipped" % (sr_path, e, label))
                return None
            a._from_study(sr)
        else:
            warn("%s missing: the ensemble is rebuilt from %s/cases/*/results.json" % (sr_path, path))
            a._from_case_dirs()
        a.ok = True
        return a

    def _from_study(self, sr):
        self.study = sr.get("study") or {}
        for c in sr.get("cases") or []:
            if not isinstance(c, dict):
                continue
            if c.get("status") != "finished":
                continue
            self.runs_all.append(Run(self, c))
        for e in sr.get("ensemble") or []:
            if isinstance(e, dict) and xkey(e.get("X")) is not None:
                self.ensemble[(e.get("case"), xkey(e.get("X")))] = e
        for f in sr.get("fits") or []:
            if isinstance(f, dict) and f.get("quantity", "mu") == "mu":
                self.fits.setdefault(f.get("case"), f)

    def _from_case_dirs(self):
        cdir = os.path.join(self.path, "cases")
        names = sorted(os.listdir(cdir)) if os.path.isdir(cdir) else []
        runs = []
        for n in names:
            res = read_json(os.path.join(cdir, n, "results.json"), quiet=True)
            if not isinstance(res, dict) or not res.get("final_state_digest"):
                continue
            s = res.get("sample") or {}
            runs.append(Run(self, {"name": n, "case": s.get("case"), "X": s.get("X"), "seed": s.get("seed"),
                                   "dir": "cases/" + n, "status": "finished", "same_as": None,
                                   "filling_height": res.get("filling_height")}))
        have = {(r.case, r.X) for r in runs}
        # A reused point pools every seed of the model it reuses, as study
        # --collect does (docs/study.md, "Identical models run once").
        for (case, X), src in REUSE.items():
            if (case, X) in have:
                continue
            for r in [r for r in runs if r.case == src and r.X == X]:
                e = dict(r.entry, case=case, name="%s_X%g_s%s" % (case, X, r.seed), same_as=r.name)
                runs.append(Run(self, e))
        self.runs_all = runs
        xs = sorted({r.X for r in runs if r.X is not None})
        cases = [c for c in CASES if any(r.case == c for r in runs)]
        cases += sorted({r.case for r in runs if r.case not in CASES and r.case})
        self.study = {"X": xs, "cases": cases}
        for case in cases:
            for X in xs:
                members = [r for r in runs if r.case == case and r.X == X]
                if not members:
                    continue
                e = {"case": case, "X": X, "runs": len(members)}
                for q, (vk, bk, fk) in ENSEMBLE_Q.items():
                    vals, errs = [], []
                    for r in members:
                        v, err = r.value(vk, (bk, fk))
                        vals.append(v)
                        errs.append(0.0 if bk is None and fk is None else err)
                    m, err, n = pool_runs(vals, errs)
                    e[q] = {"mean": m, "err": err, "runs": n}
                self.ensemble[(case, X)] = e
            quad = case not in MU_FIXED
            pts = [(X, self.ensemble[(case, X)]["mu"]) for X in xs if (case, X) in self.ensemble]
            f = weighted_line_fit([p[0] ** 2 if quad else p[0] for p in pts],
                                  [p[1]["mean"] for p in pts], [p[1]["err"] for p in pts])
            self.fits[case] = {"case": case, "model": "mu = mu_0 + a X^2" if quad else "mu = mu_0 + a X",
                               "ok": f["ok"], "mu_0": f["c0"], "mu_0_err": f["c0_err"], "a": f["c1"],
                               "a_err": f["c1_err"], "chi2": f["chi2"], "dof": f["dof"], "n_points": f["n"],
                               "weighted": True, "note": "rebuilt by protocol_report.py"}

    # -- access -------------------------------------------------------------
    def xs(self, case=None):
        xs = self.study.get("X") or []
        xs = [xkey(x) for x in xs if xkey(x) is not None]
        if not xs:
            xs = sorted({k[1] for k in self.ensemble})
        return sorted(set(xs))

    def cases(self):
        c = self.study.get("cases") or sorted({k[0] for k in self.ensemble})
        return [x for x in c if isinstance(x, str)]

    def realisation_sd(self, q):
        """The realisation spread sigma_R of quantity q that a single run's block
        error cannot see, from the real case's points with several seeds
        (random-effects model, pooled over X by degrees of freedom):
        sigma_R^2 = sum_X (n_X - 1) (s_X^2 - mean_j e_j^2) / sum_X (n_X - 1),
        s_X the seeds' sample standard deviation and e_j their block errors;
        0 when the seeds scatter no more than their block errors say; NaN
        without a point of two seeds or more."""
        if not hasattr(self, "_floor"):
            self._floor = {}
        if q not in self._floor:
            vk, bk, fk = ENSEMBLE_Q[q]
            num = den = 0.0
            for X in {r.X for r in self.runs("real")}:
                pairs = [r.value(vk, (bk, fk)) for r in self.runs("real", X)]
                pairs = [(v, e) for v, e in pairs if isfin(v, e)]
                if len(pairs) < 2:
                    continue
                v = np.array([p[0] for p in pairs])
                e = np.array([p[1] for p in pairs])
                num += (len(v) - 1) * (np.var(v, ddof=1) - np.mean(e * e))
                den += len(v) - 1
            self._floor[q] = math.sqrt(max(0.0, num / den)) if den > 0 else NAN
            # A sibling's (the same wedge through another window, with seeds
            # at a mixed X) stands in where this archive has no seeds, and
            # bounds it from below otherwise: seeds at X = 0 alone scatter
            # less than a mixture's.
            fb = getattr(self, "floor_fallback", None)
            if fb is not None:
                f = fb.realisation_sd(q)
                if isfin(f) and not (isfin(self._floor[q]) and self._floor[q] >= f):
                    self._floor[q] = f
                    self.floor_note = "the larger of this study's and %s's realisation spread" % fb.label
        return self._floor[q]

    def ens(self, case, X, q):
        """(mean, err) of the ensemble of (case, X) for quantity q. A point of
        one run adds the realisation spread of the real case's seeds
        (realisation_sd) to its block error in quadrature, so that its error
        bar covers what a second seed would show."""
        e = self.ensemble.get((case, xkey(X)))
        if not e:
            return NAN, NAN
        d = e.get(q) or {}
        m, err = fnum(d.get("mean")), fnum(d.get("err"))
        runs = d.get("runs", e.get("runs"))
        if runs == 1 and q in ENSEMBLE_Q and ENSEMBLE_Q[q][1] is not None:
            floor = self.realisation_sd(q)
            if isfin(floor, err):
                err = math.sqrt(err * err + floor * floor)
        return m, err

    def ens_runs(self, case, X):
        e = self.ensemble.get((case, xkey(X))) or {}
        try:
            return int(e.get("runs") or 0)
        except (TypeError, ValueError):
            return 0

    def runs(self, case, X=None, seed=None):
        out = [r for r in self.runs_all if r.case == case and (X is None or r.X == xkey(X))
               and (seed is None or r.seed == seed)]
        return sorted(out, key=lambda r: (r.X if r.X is not None else -1, r.seed or 0))

    def run(self, case, X, seed=1):
        r = self.runs(case, X, seed)
        if r:
            return r[0]
        r = self.runs(case, X)
        return r[0] if r else None

    def fit(self, case):
        """The mu(X) fit of a case. study --collect's fit (study_fits.csv) when
        every point has several seeds; else refitted here with ens() errors,
        i.e. with the realisation spread added to the single-run points, so
        that the coefficients' errors include it."""
        f = self.fits.get(case)
        xs = [X for X in self.xs() if (case, X) in self.ensemble]
        single = [X for X in xs if self.ens_runs(case, X) == 1]
        if single and isfin(self.realisation_sd("mu")):
            quad = case not in MU_FIXED
            pts = [(X,) + self.ens(case, X, "mu") for X in xs]
            pts = [p for p in pts if isfin(p[1], p[2])]
            r = weighted_line_fit([p[0] ** 2 if quad else p[0] for p in pts], [p[1] for p in pts],
                                  [p[2] for p in pts])
            f = {"case": case, "model": "mu = mu_0 + a X^2" if quad else "mu = mu_0 + a X", "ok": r["ok"],
                 "mu_0": r["c0"], "mu_0_err": r["c0_err"], "a": r["c1"], "a_err": r["c1_err"], "chi2": r["chi2"],
                 "dof": r["dof"], "n_points": r["n"], "weighted": True,
                 "note": "refitted with the realisation spread on %d single-run point(s)" % len(single)}
        return f if f and f.get("ok") and isfin(f.get("mu_0"), f.get("a")) else None


# ---------------------------------------------------------------------------
# Derived data
# ---------------------------------------------------------------------------

def pooled_profile(runs):
    """R_c(z), W(z) of several runs pooled per height with pool_runs: the
    runs valid at a height (profile.csv valid = 1) contribute their value
    with their block s.e. (fit error when the blocks give none); a height is
    kept when at least half of the runs with a profile are valid there.
    Returns dict z, R_c, R_c_err, W, W_err, n (arrays) or None."""
    profs = [p for p in (r.profile() for r in runs) if p is not None]
    if not profs:
        return None
    zs = sorted({round(float(z), 7) for p in profs for z in p["z"] if math.isfinite(z)})
    out = {k: [] for k in ("z", "R_c", "R_c_err", "W", "W_err", "n")}
    for z in zs:
        vals = {"R_c": ([], []), "W": ([], [])}
        for p in profs:
            idx = np.where(np.isclose(p["z"], z, atol=1e-9))[0]
            if idx.size == 0:
                continue
            i = idx[0]
            if not (p["valid"][i] > 0.5):
                continue
            for q in ("R_c", "W"):
                e = p[q + "_be"][i]
                if not math.isfinite(e):
                    e = p[q + "_err"][i]
                vals[q][0].append(p[q][i])
                vals[q][1].append(e)
        n = len(vals["W"][0])
        if n == 0 or n < 0.5 * len(profs):
            continue
        out["z"].append(z)
        out["n"].append(n)
        for q in ("R_c", "W"):
            m, e, _ = pool_runs(*vals[q])
            out[q].append(m)
            out[q + "_err"].append(e)
    if not out["z"]:
        return None
    return {k: np.array(v, dtype=float) for k, v in out.items()}


def evolution_window_mean(run, q, lo, hi):
    """Mean and s.e. (s/sqrt(n)) of quantity q over the evolution windows of
    a run with lo <= lambda_begin <= hi (W and R_c only where band_valid)."""
    e = run.evolution()
    if e is None or q not in e:
        return NAN, NAN, 0
    lam = e["lambda_begin"]
    sel = (lam >= lo - 1e-9) & (lam <= hi + 1e-9)
    v = e[q].copy()
    if q in ("W", "R_c") and "band_valid" in e:
        v[~(e["band_valid"] > 0.5)] = NAN
    return mean_se(v[sel])


def evolution_series(run, q):
    """(lambda_mid, lambda_begin, value, error) of an evolution quantity.
    q may be 'z_A_minus_z_B' / 'r_A_minus_r_B'. W, R_c only where band_valid."""
    e = run.evolution()
    if e is None:
        return None
    lb = e["lambda_begin"]
    le = e.get("lambda_end", lb + 2.5)
    mid = 0.5 * (lb + le)
    if q == "z_A_minus_z_B":
        v, err = e.get("mean_z_A", np.nan * lb) - e.get("mean_z_B", np.nan * lb), np.full(lb.shape, NAN)
    elif q == "r_A_minus_r_B":
        v, err = e.get("mean_r_A", np.nan * lb) - e.get("mean_r_B", np.nan * lb), np.full(lb.shape, NAN)
    else:
        if q not in e:
            return None
        v = e[q].copy()
        err = e.get(q + "_err", np.full(lb.shape, NAN)).copy()
    if q in ("W", "R_c") and "band_valid" in e:
        bad = ~(e["band_valid"] > 0.5)
        v[bad] = NAN
        err[bad] = NAN
    return mid, lb, v, err


# ---------------------------------------------------------------------------
# Formatting
# ---------------------------------------------------------------------------

def f_mm(v, e=None, sign=False):
    """A length in m as 'v ± e' in mm with 2 decimals ('—' when missing)."""
    v = fnum(v)
    if not math.isfinite(v):
        return "—"
    s = ("%+.2f" if sign else "%.2f") % (v * 1e3)
    if e is not None:
        e = fnum(e)
        s += " ± " + ("%.2f" % (e * 1e3) if math.isfinite(e) else "?")
    return s


def f_mu(v, e=None, sign=False):
    v = fnum(v)
    if not math.isfinite(v):
        return "—"
    s = ("%+.3f" if sign else "%.3f") % v
    if e is not None:
        e = fnum(e)
        s += " ± " + ("%.3f" % e if math.isfinite(e) else "?")
    return s


def f_pct(v, e=None):
    """A fraction as '+v ± e %' with 1 decimal."""
    v = fnum(v)
    if not math.isfinite(v):
        return "—"
    s = "%+.1f" % (100 * v)
    if e is not None:
        e = fnum(e)
        s += " ± " + ("%.1f" % (100 * e) if math.isfinite(e) else "?")
    return s + " %"


def f_sig(s):
    """|s| as 'n.nσ' (two decimals next to the 2σ and 3σ verdict edges)."""
    s = fnum(s)
    if not math.isfinite(s):
        return "?σ"
    s = abs(s)
    return ("%.2fσ" if 1.95 <= s < 2.05 or 2.95 <= s < 3.05 else "%.1fσ") % s


def f_x(x):
    return "%g" % x


def f_lam(v):
    v = fnum(v)
    return "%.1f" % v if math.isfinite(v) else "—"


# ---------------------------------------------------------------------------
# Figures
# ---------------------------------------------------------------------------

def style():
    plt.rcParams.update({
        "font.size": 9, "axes.labelsize": 9, "axes.titlesize": 9, "legend.fontsize": 7,
        "xtick.labelsize": 8, "ytick.labelsize": 8, "xtick.direction": "in", "ytick.direction": "in",
        "xtick.top": True, "ytick.right": True, "axes.linewidth": 0.8, "lines.linewidth": 1.2,
        "errorbar.capsize": 2, "savefig.dpi": 200, "figure.dpi": 100, "pdf.fonttype": 42,
    })


def save(fig, outdir, name):
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(outdir, name + "." + ext), bbox_inches="tight", dpi=200)
    plt.close(fig)
    print("%s: wrote figures/%s.png, .pdf" % (PROG, name))


def leg(ax, **kw):
    """ax.legend(**kw) when the axes has labelled artists."""
    h, l = ax.get_legend_handles_labels()
    if h:
        ax.legend(**kw)


def no_data(ax, text="no data"):
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", color="0.5", fontsize=9)


def xcolor(X):
    return X_COLOR.get(xkey(X), plt.cm.viridis(float(X)))


def erf_profile(r, R_c, W):
    return np.array([0.5 - 0.5 * math.erf((x - R_c) / W) for x in r])


def mark_rs(ax, Rs):
    """R_s as a triangle on the floor with its label."""
    if not isfin(Rs):
        return
    lo, hi = ax.get_ylim()
    ax.plot([Rs * 1e3], [lo], marker="^", ms=7, color="k", mec="w", mew=0.8, clip_on=False, zorder=5, ls="none")
    ax.text(Rs * 1e3 + 1.0, lo + 0.04 * (hi - lo), r"$R_s$", fontsize=8, va="bottom", zorder=5,
            bbox=dict(boxstyle="round,pad=0.1", fc="w", ec="none", alpha=0.8))


def draw_map(ax, run, field, cmap, vmin, vmax, scale=1.0):
    f = run.fields()
    if f is None or field not in f:
        no_data(ax, "%s: no fields" % run.name)
        return None
    r, z = f["r"] * 1e3, f["z"] * 1e3
    dr = np.diff(r).mean()
    dz = np.diff(z).mean()
    re = np.concatenate([r - dr / 2, [r[-1] + dr / 2]])
    ze = np.concatenate([z - dz / 2, [z[-1] + dz / 2]])
    v = np.where(f["mask"], f[field] * scale, np.nan)
    im = ax.pcolormesh(re, ze, np.ma.masked_invalid(v), cmap=cmap, vmin=vmin, vmax=vmax, shading="flat",
                       rasterized=True)
    zt = z[np.any(f["mask"], axis=1)]
    ax.set_xlim(re[0], re[-1])
    ax.set_ylim(0, (zt.max() + dz) if zt.size else ze[-1])
    return im


def band_lines(ax, run, edges=True, color="w", ecolor=None):
    """R_c(z) (and R_c +- W) of the valid rows of profile.csv, with block errors."""
    p = run.profile()
    if p is None:
        return False
    ok = (p["valid"] > 0.5) & np.isfinite(p["R_c"]) & np.isfinite(p["W"])
    if not ok.any():
        return False
    z = p["z"][ok] * 1e3
    rc, w = p["R_c"][ok] * 1e3, p["W"][ok] * 1e3
    erc, ew = p["R_c_be"][ok] * 1e3, p["W_be"][ok] * 1e3
    erc = np.where(np.isfinite(erc), erc, 0)
    ew = np.where(np.isfinite(ew), ew, 0)
    ax.errorbar(rc, z, xerr=erc, color=color, ecolor=ecolor or color, lw=1.2, ms=2.5, marker="o",
                elinewidth=0.8, capsize=1.5, label=r"$R_c(z)$")
    if edges:
        ee = np.hypot(erc, ew)
        ax.errorbar(rc - w, z, xerr=ee, color=color, ecolor=ecolor or color, lw=1.0, ls="--", elinewidth=0.6,
                    capsize=1.2, label=r"$R_c \pm W$")
        ax.errorbar(rc + w, z, xerr=ee, color=color, ecolor=ecolor or color, lw=1.0, ls="--", elinewidth=0.6,
                    capsize=1.2)
    return True


def fig_omega_maps(A, outdir):
    xs = A.xs() or list(DEFAULT_X)
    n = len(xs)
    ncol = 2
    nrow = int(math.ceil(n / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(7.4, 1.75 * nrow + 0.4), sharex=True, sharey=True,
                             squeeze=False, constrained_layout=True)
    im = None
    for k, ax in enumerate(axes.flat):
        if k >= n:
            ax.set_visible(False)
            continue
        X = xs[k]
        run = A.run("real", X, 1)
        ax.set_title("X = %g" % X + ("" if run is None else " (%s)" % run.name), fontsize=8)
        if run is None:
            warn("omega_maps: real X = %g seed 1 missing" % X)
            no_data(ax)
            continue
        w0 = run.omega_o
        if not isfin(w0):
            no_data(ax, "no omega_o")
            continue
        m = draw_map(ax, run, "omega", "viridis", 0.0, 1.0, 1.0 / w0)
        if m is None:
            continue
        if im is None:
            first = ax
        im = m
        band_lines(ax, run, edges=False, color="tab:red")
        mark_rs(ax, run.split_radius)
    for ax in axes[-1, :]:
        ax.set_xlabel(r"$r$ [mm]")
    for ax in axes[:, 0]:
        ax.set_ylabel(r"$z$ [mm]")
    if im is not None:
        fig.colorbar(im, ax=axes, label=r"$\omega/\omega_o$", shrink=0.6, aspect=30)
        leg(first, loc="upper left", fontsize=7, framealpha=0.8)
    fig.suptitle(r"$\omega(r,z)/\omega_o$, real case, seed 1, with $R_c(z)$ (valid heights, block errors)",
                 fontsize=9)
    save(fig, outdir, "omega_maps")


def nearest_rows(zgrid, targets):
    out = []
    for t in targets:
        i = int(np.argmin(np.abs(zgrid - t)))
        if i not in out:
            out.append(i)
    return out


def fig_omega_profiles(A, outdir, X=0.5, targets=(4e-3, 8e-3, 12e-3, 16e-3)):
    fig, ax = plt.subplots(figsize=(5.2, 3.6))
    run = A.run("real", X, 1)
    name = "omega_profiles_X%g" % X
    f = run.fields() if run else None
    if run is None or f is None or "omega" not in f or not isfin(run.omega_o):
        warn("%s: real X = %g seed 1 fields missing" % (name, X))
        no_data(ax)
        save(fig, outdir, name)
        return
    p = run.profile()
    w0 = run.omega_o
    cols = plt.cm.plasma(np.linspace(0.0, 0.8, len(targets)))
    for c, i in zip(cols, nearest_rows(f["z"], targets)):
        z = f["z"][i]
        m = f["mask"][i]
        r = f["r"][m]
        om = f["omega"][i][m] / w0
        lab = "z = %.1f mm" % (z * 1e3)
        if p is not None:
            j = int(np.argmin(np.abs(p["z"] - z)))
            rc, w = p["R_c"][j], p["W"][j]
            if isfin(rc, w) and abs(p["z"][j] - z) < 1e-6 and w > 0:
                lab += r": $R_c$ = %s mm, $W$ = %s mm" % (f_mm(rc, p["R_c_be"][j]), f_mm(w, p["W_be"][j]))
                if not p["valid"][j] > 0.5:
                    lab += " (height flagged invalid)"
                rr = np.linspace(f["r"][0], f["r"][-1], 300)
                ax.plot(rr * 1e3, erf_profile(rr, rc, w), color=c, lw=1.0,
                        ls="-" if p["valid"][j] > 0.5 else ":")
        ax.plot(r * 1e3, om, "o", color=c, ms=3, mfc="none", mew=0.8, label=lab)
    Rs = run.split_radius
    if isfin(Rs):
        ax.axvline(Rs * 1e3, color="0.5", ls="--", lw=0.8)
        ax.text(Rs * 1e3 + 0.5, 1.02, r"$R_s$", fontsize=8)
    ax.set_xlabel(r"$r$ [mm]")
    ax.set_ylabel(r"$\omega(r)/\omega_o$")
    ax.set_ylim(-0.05, 1.1)
    leg(ax, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False, fontsize=6.8)
    ax.set_title(r"X = %g, %s: points = fields, lines = $0.5 - 0.5\,\mathrm{erf}((r-R_c)/W)$ (profile.csv);"
                 "\nerrors: block s.e." % (X, run.name), fontsize=8)
    save(fig, outdir, name)


def fig_strain_rate(A, outdir, X=0.5):
    name = "strain_rate_X%g" % X
    fig, ax = plt.subplots(figsize=(6.2, 2.8))
    run = A.run("real", X, 1)
    f = run.fields() if run else None
    if run is None or f is None or "gamma_dot" not in f:
        warn("%s: real X = %g seed 1 fields missing" % (name, X))
        no_data(ax)
        save(fig, outdir, name)
        return
    # colour scale from the bulk above the glued layer: the split's corner is singular
    g = np.where(f["mask"] & (f["z"][:, None] > 2.5e-3), f["gamma_dot"], np.nan)
    vmax = np.nanpercentile(g, 99.5) if np.isfinite(g).any() else 1.0
    im = draw_map(ax, run, "gamma_dot", "magma_r", 0.0, vmax)
    band_lines(ax, run, edges=True, color="c")
    mark_rs(ax, run.split_radius)
    fig.colorbar(im, ax=ax, label=r"$\dot\gamma$ [1/s]", extend="max")
    ax.set_xlabel(r"$r$ [mm]")
    ax.set_ylabel(r"$z$ [mm]")
    leg(ax, loc="upper left", frameon=False, fontsize=7)
    ax.set_title(r"$\dot\gamma(r,z)$, X = %g (%s); $R_c$, $R_c \pm W$ from profile.csv (block errors)"
                 % (X, run.name), fontsize=8)
    save(fig, outdir, name)


def fig_band_vs_height(A, outdir, xs=(0.0, 0.5, 1.0)):
    fig, ax = plt.subplots(figsize=(5.2, 3.8))
    fig2, (bx, cx) = plt.subplots(1, 2, figsize=(7.4, 3.2), constrained_layout=True)
    any_ = False
    zt, Rs = NAN, NAN
    for X in xs:
        runs = A.runs("real", X)
        prof = pooled_profile(runs)
        c = xcolor(X)
        mk = X_MARKER.get(xkey(X), "o")
        if prof is None:
            warn("band_vs_height: no profiles for real X = %g" % X)
            continue
        any_ = True
        zt = runs[0].z_top if not isfin(zt) else zt
        Rs = runs[0].split_radius if not isfin(Rs) else Rs
        z = prof["z"] * 1e3
        rc, erc, w, ew = prof["R_c"] * 1e3, prof["R_c_err"] * 1e3, prof["W"] * 1e3, prof["W_err"] * 1e3
        lab = "X = %g (%d seed%s)" % (X, len(runs), "s" if len(runs) > 1 else "")
        ax.errorbar(rc, z, xerr=erc, color=c, marker=mk, ms=3, lw=1.1, label=lab)
        ee = np.hypot(erc, ew)
        ax.errorbar(rc - w, z, xerr=ee, color=c, ls="--", lw=0.9, elinewidth=0.6)
        ax.errorbar(rc + w, z, xerr=ee, color=c, ls="--", lw=0.9, elinewidth=0.6)
        # Fig. 5c, d
        Wt, eWt = A.ens("real", X, "W")
        H, eH = A.ens("real", X, "H")
        if isfin(Wt, H) and H > 0:
            q = np.array([ratio(a, ea, Wt, eWt) for a, ea in zip(prof["W"], prof["W_err"])])
            bx.errorbar(prof["z"] / H, q[:, 0], yerr=q[:, 1], color=c, marker=mk, ms=3, lw=1.0, label=lab)
        if isfin(Rs):
            cx.errorbar(prof["z"] / Rs, prof["R_c"] / Rs, yerr=prof["R_c_err"] / Rs, color=c, marker=mk, ms=3,
                        lw=1.0, label=lab)
    if not any_:
        no_data(ax)
        no_data(bx)
        no_data(cx)
    else:
        ax.set_ylim(0, ax.get_ylim()[1])
        ax.plot([], [], "k-", marker="o", ms=3, label=r"solid: $R_c$")
        ax.plot([], [], "k--", label=r"dashed: $R_c \pm W$")
        if isfin(zt):
            ax.axhline(zt * 1e3, color="0.4", ls=":", lw=0.9)
            ax.text(ax.get_xlim()[0] + 0.5, zt * 1e3 + 0.2, r"$z_\mathrm{top}$", fontsize=8)
        mark_rs(ax, Rs)
        leg(ax, loc="lower left", frameon=False, fontsize=6.5, ncol=1)
        bx.axhline(1.0, color="0.6", lw=0.6)
        leg(bx, frameon=False, fontsize=7)
        leg(cx, frameon=False, fontsize=7)
    ax.set_xlabel(r"$r$ [mm]")
    ax.set_ylabel(r"$z$ [mm]")
    ax.set_title("Band centre and edges against height, real case, seeds pooled\n"
                 "(valid heights; errors: block s.e. pooled over seeds)", fontsize=8)
    bx.set_xlabel(r"$z/H$")
    bx.set_ylabel(r"$W/W_\mathrm{top}$")
    bx.set_title(r"(c) $W_\mathrm{top}$ = ensemble $W$ at $z_\mathrm{top}$", fontsize=8)
    cx.set_xlabel(r"$z/R_s$")
    cx.set_ylabel(r"$R_c/R_s$")
    cx.set_title("(d)", fontsize=8)
    save(fig, outdir, "band_vs_height")
    save(fig2, outdir, "width_vs_height")


def draw_ens(ax, A, case, q, scale=1e3, dx=0.0, label=None, seeds=False, fit_line=False, **kw):
    """Ensemble points of (case, q) against X with error bars; returns the xs drawn."""
    col, mk = CASE_STYLE.get(case, ("0.3", "o"))
    xs, ys, es = [], [], []
    for X in A.xs():
        m, e = A.ens(case, X, q)
        if isfin(m):
            xs.append(X)
            ys.append(m * scale)
            es.append(e * scale if isfin(e) else 0.0)
    if not xs:
        return []
    lab = label if label is not None else CASE_LABEL.get(case, case)
    if fit_line:
        f = weighted_line_fit(xs, ys, es)
        if f["ok"]:
            lab += " (slope %+.2f ± %.2f%s per unit X)" % (f["c1"], f["c1_err"], " mm" if scale == 1e3 else "")
            xx = np.array([0, 1.0])
            ax.plot(xx + dx, f["c0"] + f["c1"] * xx, color=col, ls=":", lw=0.8)
    ax.errorbar(np.array(xs) + dx, ys, yerr=es, color=col, marker=mk, ms=4, lw=1.0, label=lab, **kw)
    if seeds:
        first = True
        for X in xs:
            for r in A.runs(case, X):
                vk, bk, fk = ENSEMBLE_Q[q]
                v, e = r.value(vk, (bk, fk))
                if isfin(v):
                    ax.errorbar(X + dx + 0.012, v * scale, yerr=(e * scale if isfin(e) else 0), color=col,
                                marker=".", ms=3, lw=0, elinewidth=0.5, alpha=0.35,
                                label="single runs (block err)" if first else None)
                    first = False
    return xs


def fig_W_Rc_real(A, outdir):
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(7.2, 3.0), constrained_layout=True)
    xs = draw_ens(a1, A, "real", "W", label="real, ensemble", seeds=True)
    draw_ens(a2, A, "real", "R_c", label="real, ensemble", seeds=True)
    for ax, q, fac, lab in ((a1, "W", 1 + PAPER_DW_MAX, r"paper: $W(0)\times1.22$ at X = 0.5"),
                            (a2, "R_c", 1 + PAPER_DRC_MIN, r"paper: $R_c(0)\times0.98$ at X = 0.5")):
        v0, _ = A.ens("real", 0.0, q)
        if isfin(v0):
            ax.plot([0.5], [v0 * fac * 1e3], marker="*", ms=9, color="tab:purple", mfc="none", ls="none", label=lab)
    if not xs:
        warn("W_Rc_real: no real-case ensemble")
        no_data(a1)
        no_data(a2)
    for ax, q in ((a1, r"$W$ at $z_\mathrm{top}$ [mm]"), (a2, r"$R_c$ at $z_\mathrm{top}$ [mm]")):
        ax.set_xlabel(r"$X$")
        ax.set_ylabel(q)
        ax.set_xlim(-0.05, 1.08)
        if xs:
            leg(ax, frameon=False, fontsize=7)
    fig.suptitle("Real case: ensemble mean ± err (seeds pooled); faint: each run", fontsize=9)
    save(fig, outdir, "W_Rc_real")


def fig_W_Rc_cases(A, outdir):
    fig, axes = plt.subplots(2, 2, figsize=(7.4, 5.6), constrained_layout=True, sharex=True)
    groups = ((E_FIXED, "E fixed, friction varies"), (MU_FIXED, r"$\mu$ fixed, E varies"))
    for row, (cases, title) in enumerate(groups):
        for col, q in enumerate(("W", "R_c")):
            ax = axes[row, col]
            drawn = draw_ens(ax, A, "real", q, dx=0.0, alpha=0.5)
            for k, c in enumerate(cases):
                d = draw_ens(ax, A, c, q, dx=0.01 * (k + 1), fit_line=True)
                if not d:
                    warn("W_Rc_cases: no ensemble for %s" % c)
                drawn += d
            if not drawn:
                no_data(ax)
            else:
                leg(ax, frameon=False, fontsize=6.5)
            ax.set_ylabel((r"$W$" if q == "W" else r"$R_c$") + r" at $z_\mathrm{top}$ [mm]")
            ax.set_title("(%s) %s" % ("abcd"[2 * row + col], title), fontsize=8)
            ax.set_xlim(-0.05, 1.08)
            if row == 1:
                ax.set_xlabel(r"$X$")
    fig.suptitle("Simplified cases against the real case (ensemble ± err; dotted: weighted line fit)", fontsize=9)
    save(fig, outdir, "W_Rc_cases")


def fig_mu(A, outdir):
    fig, ax = plt.subplots(figsize=(5.4, 4.0))
    xx = np.linspace(0, 1, 101)
    any_ = False
    for k, case in enumerate(CASES):
        col, _ = CASE_STYLE[case]
        f = A.fit(case)
        lab = CASE_LABEL[case]
        if f:
            quad = "X^2" in (f.get("model") or "")
            lab += r": $\mu_0$ = %s, $a$ = %s (%s)" % (f_mu(f["mu_0"], f.get("mu_0_err")), f_mu(f["a"], f.get("a_err")),
                                                        r"$aX^2$" if quad else r"$aX$")
            ax.plot(xx, f["mu_0"] + f["a"] * (xx ** 2 if quad else xx), color=col, lw=0.9)
        d = draw_ens(ax, A, case, "mu", scale=1.0, dx=0.008 * (k - 2), label=lab, ls="none")
        if not d:
            warn("mu: no ensemble for %s" % case)
        any_ = any_ or bool(d)
    ax.plot(xx, PAPER_MU0 + PAPER_A * xx ** 2, "k--", lw=1.0, label=r"paper: $0.14 + 0.18X^2$")
    if not any_:
        no_data(ax)
    ax.set_xlabel(r"$X$")
    ax.set_xlim(-0.05, 1.08)
    ax.set_ylabel(r"macroscopic friction $\mu$")
    leg(ax, frameon=False, fontsize=6.3, loc="upper left")
    ax.set_title(r"$\mu(X)$: ensemble ± err, lines: fits of study_results.json", fontsize=8)
    save(fig, outdir, "mu")


def fig_segregation(A, outdir):
    fig, axes = plt.subplots(1, 3, figsize=(8.6, 3.0), constrained_layout=True)
    xs = A.xs()
    any_ = False
    for ax, (qa, qb, lab) in zip(axes[:2], (("mean_r_A", "mean_r_B", r"mean $r$ [mm]"),
                                            ("mean_z_A", "mean_z_B", r"mean $z$ [mm]"))):
        for q, sp, col, mk in ((qa, "A (soft)", "tab:blue", "o"), (qb, "B (hard)", "tab:red", "s")):
            pts = [(X,) + A.ens("real", X, q) for X in xs]
            pts = [p for p in pts if isfin(p[1])]
            if pts:
                any_ = True
                ax.errorbar([p[0] for p in pts], [p[1] * 1e3 for p in pts],
                            yerr=[(p[2] if isfin(p[2]) else 0) * 1e3 for p in pts],
                            color=col, marker=mk, ms=4, lw=1.0, label=sp)
        ax.set_xlabel(r"$X$")
        ax.set_xlim(-0.05, 1.05)
        ax.set_ylabel(lab)
        leg(ax, frameon=False, fontsize=7)
    ax = axes[2]
    for q, col, mk, paper, lab in (("r_A_minus_r_B", "tab:purple", "o", PAPER_DR, r"$r_A - r_B$"),
                                   ("z_A_minus_z_B", "tab:green", "s", PAPER_DZ, r"$z_A - z_B$")):
        pts = [(X,) + A.ens("real", X, q) for X in xs]
        pts = [p for p in pts if isfin(p[1])]
        if pts:
            any_ = True
            ax.errorbar([p[0] for p in pts], [p[1] * 1e3 for p in pts],
                        yerr=[(p[2] if isfin(p[2]) else 0) * 1e3 for p in pts], color=col, marker=mk, ms=4,
                        lw=1.0, label=lab)
        ax.axhline(paper * 1e3, color=col, ls="--", lw=0.9, label="paper %s = %.1f mm" % (lab, paper * 1e3))
    ax.axhline(0, color="0.6", lw=0.5)
    ax.set_xlabel(r"$X$")
    ax.set_xlim(-0.05, 1.05)
    ax.set_ylabel("difference A − B [mm]")
    leg(ax, frameon=True, framealpha=0.8, fontsize=6.5, loc="best")
    if not any_:
        for a in axes:
            no_data(a)
    fig.suptitle("Segregation, real case: block means over the main window, ensemble ± err", fontsize=9)
    save(fig, outdir, "segregation")


STEADY_ROWS = (("W", r"$W$ [mm]", 1e3), ("R_c", r"$R_c$ [mm]", 1e3), ("mu", r"$\mu$", 1.0),
               ("mean_r", r"mean $r$ [mm]", 1e3), ("mean_z", r"mean $z$ [mm]", 1e3))


def draw_steady_column(axes, A, case, xs):
    """One column of the steady-state figure: every run of `case`, coloured by X."""
    drawn = False
    for X in xs:
        for r in A.runs(case, X):
            if r.entry.get("same_as") and case != "real":
                pass  # reused run: drawn like the others, it is this case's run too
            e = r.evolution()
            if e is None:
                continue
            drawn = True
            c = xcolor(X)
            lw = 1.2 if r.seed == 1 else 0.6
            al = 1.0 if r.seed == 1 else 0.6
            for ax, (q, _, sc) in zip(axes, STEADY_ROWS):
                if q in ("mean_r", "mean_z"):
                    mid = 0.5 * (e["lambda_begin"] + e.get("lambda_end", e["lambda_begin"] + 2.5))
                    for sp, ls in (("A", "-"), ("B", "--")):
                        k = q + "_" + sp
                        if k in e and np.isfinite(e[k]).any():
                            ax.plot(mid, e[k] * sc, color=c, lw=lw, alpha=al, ls=ls)
                    continue
                s = evolution_series(r, q)
                if s is None:
                    continue
                mid, _, v, err = s
                ax.plot(mid, v * sc, color=c, lw=lw, alpha=al)
                ok = np.isfinite(v) & np.isfinite(err)
                if ok.any():
                    ax.fill_between(mid, np.where(ok, (v - err) * sc, np.nan), np.where(ok, (v + err) * sc, np.nan),
                                    color=c, alpha=0.15 * al, lw=0)
    for ax in axes:
        ax.set_xlim(0, 102)
        ax.axvspan(*PAPER_SETTLE, color="0.85", lw=0, zorder=0)
        ax.axvspan(80, 100, color="lightsteelblue", alpha=0.5, lw=0, zorder=0)
    if not drawn:
        for ax in axes:
            no_data(ax)
    return drawn


def steady_legend(fig, xs, loc="upper center"):
    h = [Line2D([], [], color=xcolor(X), lw=1.2, label="X = %g" % X) for X in xs]
    h += [Line2D([], [], color="0.3", lw=1.2, label="seed 1"), Line2D([], [], color="0.3", lw=0.6, alpha=0.6,
                                                                       label="seeds 2, 3"),
          Line2D([], [], color="0.3", ls="-", label="species A"), Line2D([], [], color="0.3", ls="--",
                                                                          label="species B"),
          Patch(color="0.85", label=r"$\lambda$ 20–30 (paper's settling)"),
          Patch(color="lightsteelblue", alpha=0.5, label=r"$\lambda$ 80–100 (window)")]
    fig.legend(handles=h, loc=loc, ncol=7, frameon=False, fontsize=6.5, bbox_to_anchor=(0.5, 1.0))


def fig_steady_state(A, outdir):
    xs = A.xs() or list(DEFAULT_X)
    fig, axes = plt.subplots(5, 1, figsize=(6.6, 8.6), sharex=True)
    if not draw_steady_column(axes, A, "real", xs):
        warn("steady_state: no evolution.csv for the real case")
    for ax, (_, lab, _) in zip(axes, STEADY_ROWS):
        ax.set_ylabel(lab)
    axes[-1].set_xlabel(r"shear displacement $\lambda$ [rad] (window centre)")
    axes[0].set_title("Real case: 2.5-rad evolution windows (shading: fit error; W, R_c at z_top, valid fits)",
                      fontsize=8)
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    steady_legend(fig, xs)
    save(fig, outdir, "steady_state")
    fig, axes = plt.subplots(5, len(SIMPLIFIED), figsize=(11.5, 8.6), sharex=True, sharey="row")
    for j, case in enumerate(SIMPLIFIED):
        if not draw_steady_column(axes[:, j], A, case, xs):
            warn("steady_state_cases: no evolution.csv for %s" % case)
        axes[0, j].set_title(CASE_LABEL[case], fontsize=9)
        axes[-1, j].set_xlabel(r"$\lambda$ [rad]")
    for ax, (_, lab, _) in zip(axes[:, 0], STEADY_ROWS):
        ax.set_ylabel(lab)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    steady_legend(fig, xs)
    save(fig, outdir, "steady_state_cases")


def fig_wedge_vs_full(A, F, outdir, xs=(0.5, 0.0)):
    fig, axes = plt.subplots(3, len(xs), figsize=(7.6, 6.6), sharex=True, squeeze=False)
    rows = (("W", r"$W$ [mm]", 1e3), ("R_c", r"$R_c$ [mm]", 1e3), ("mu", r"$\mu$", 1.0))
    seed_cols = {1: "tab:blue", 2: "tab:orange", 3: "tab:green"}
    for j, X in enumerate(xs):
        fulls = F.runs("real", X) if F else []
        full = fulls[0] if fulls else None
        wedge = A.runs("real", X)
        for i, (q, lab, sc) in enumerate(rows):
            ax = axes[i, j]
            ax.axvspan(25, 40, color="0.88", lw=0, zorder=0)
            drawn = False
            for r in wedge:
                s = evolution_series(r, q)
                if s is None:
                    continue
                mid, _, v, e = s
                c = seed_cols.get(r.seed, "0.5")
                ax.errorbar(mid, v * sc, yerr=np.where(np.isfinite(e), e, 0) * sc, color=c, lw=0.8, ms=2,
                            marker="o", elinewidth=0.5, capsize=1)
                drawn = True
            for r in fulls:  # seed 1 black squares, seed 2 grey diamonds
                s = evolution_series(r, q)
                if s is None:
                    continue
                mid, _, v, e = s
                ax.errorbar(mid, v * sc, yerr=np.where(np.isfinite(e), e, 0) * sc,
                            color="k" if r.seed == 1 else "0.45", lw=1.6, ms=3,
                            marker="s" if r.seed == 1 else "D", elinewidth=0.7, capsize=1.5)
                drawn = True
            if not drawn:
                no_data(ax)
            if i == 0:
                ax.set_title("X = %g" % X + ("" if full else " (no full-cell run)"), fontsize=9)
            if j == 0:
                ax.set_ylabel(lab)
            lam_full = full.evolution()["lambda_end"] if full is not None and full.evolution() is not None else None
            if lam_full is not None and np.isfinite(lam_full).any():
                ax.set_xlim(0, min(100.0, float(np.nanmax(lam_full)) + 20.0))
        axes[-1, j].set_xlabel(r"$\lambda$ [rad] (window centre)")
    h = [Line2D([], [], color=c, marker="o", ms=2, lw=0.8, label="wedge 30°, seed %d" % s) for s, c in seed_cols.items()]
    h += [Line2D([], [], color="k", marker="s", ms=3, lw=1.6, label="full 360° cell"),
          Line2D([], [], color="0.45", marker="D", ms=3, lw=1.6, label="full cell, seed 2"),
          Patch(color="0.88", label=r"comparison window $\lambda$ 25–40")]
    fig.legend(handles=h, loc="upper center", ncol=4, frameon=False, fontsize=7, bbox_to_anchor=(0.5, 0.985))
    fig.suptitle(r"Wedge against full cell: 2.5-rad evolution windows (error bars: fit errors)", fontsize=9, y=1.0)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    save(fig, outdir, "wedge_vs_full")


# ---------------------------------------------------------------------------
# Tables
# ---------------------------------------------------------------------------

def md_table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    for r in rows:
        out.append("| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |")
    return "\n".join(out)


def claim_mu(A):
    rows = []
    f = A.fit("real")
    for key, paper, name in (("mu_0", PAPER_MU0, "μ_0"), ("a", PAPER_A, "a")):
        lab = "real-case μ(X) = μ_0 + a X²: %s" % name
        if not f:
            rows.append([lab, "%.2f" % paper, "—", NO_DATA])
            continue
        v, e = fnum(f.get(key)), fnum(f.get(key + "_err"))
        verdict, s = coefficient_verdict(v, e, paper)
        extra = ", χ²/dof = %.1f/%s" % (fnum(f.get("chi2")), f.get("dof")) if isfin(f.get("chi2")) else ""
        rows.append([lab, "%.2f" % paper, f_mu(v, e),
                     verdict if verdict == NO_DATA else "%s (%s from the paper%s)" % (verdict, f_sig(s), extra)])
    return rows


def delta_series(A, case, q):
    """{X: (value/value(X=0) - 1, err)} of the ensemble of (case, q)."""
    v0, e0 = A.ens(case, 0.0, q)
    out = {}
    for X in A.xs():
        if X == 0:
            continue
        v, e = A.ens(case, X, q)
        d, de = ratio_minus_one(v, e, v0, e0)
        if isfin(d):
            out[X] = (d, de)
    return out


def claim_W(A):
    d = delta_series(A, "real", "W")
    lab = "W at z_top grows with X up to X ≈ 0.5, then narrows"
    lab2 = "size of the widening, max ΔW = W(X)/W(0) − 1"
    if not d:
        return [[lab, "max near X = 0.5, W(1) < W(0.5)", "—", NO_DATA], [lab2, "+22 %", "—", NO_DATA]], d
    xm = max(d, key=lambda x: d[x][0])
    dm, em = d[xm]
    W1, eW1 = A.ens("real", 1.0, "W")
    Wm, eWm = A.ens("real", xm, "W")
    drop, edrop = difference(Wm, eWm, W1, eW1)
    d1 = d.get(1.0, (NAN, NAN))
    sig_max = n_sigma(dm, em)
    sig_drop = n_sigma(drop, edrop)
    ours = "max ΔW = %s at X = %g (%s above 0); W(1)/W(0) − 1 = %s; W(X_max) − W(1) = %s mm (%s)" % (
        f_pct(dm, em), xm, f_sig(sig_max), f_pct(*d1), f_mm(drop, edrop), f_sig(sig_drop))
    mid = [x for x in d if 0.25 - 1e-9 <= x <= 0.75 + 1e-9]
    # A maximum clearly elsewhere: outside [0.25, 0.75] and above every
    # mid-range point by > 2 combined sigma.
    clearly_elsewhere = bool(mid) and xm not in mid and all(
        n_sigma(*difference(dm, em, d[x][0], d[x][1])) > 2 for x in mid)
    # "ΔW <= 0 within error everywhere": no X above 0 by more than 1 sigma,
    # with errors small enough that +22 % would be a > 3 sigma effect at
    # the mid-range X (else the data cannot tell).
    none_positive = all(n_sigma(v, e) <= 1 for v, e in d.values())
    resolving = bool(mid) and all(isfin(d[x][1]) and d[x][1] < PAPER_DW_MAX / 3 for x in mid)
    if not mid:
        verdict = "not resolved (no X in 0.25–0.75)"
    elif xm in mid and sig_max > 2 and isfin(sig_drop) and sig_drop > 2:
        verdict = "yes (maximum at X = %g, %s above 0, W(1) below it by %s)" % (xm, f_sig(sig_max), f_sig(sig_drop))
    elif none_positive and resolving:
        verdict = "no (ΔW ≤ 0 within 1σ at every X, errors < 7.3 % at X = 0.25–0.75)"
    elif clearly_elsewhere:
        verdict = "no (maximum at X = %g, > 2σ above every X in 0.25–0.75)" % xm
    else:
        why = []
        if xm not in mid:
            why.append("maximum at X = %g" % xm)
        if not sig_max > 2:
            why.append("max ΔW only %s above 0" % f_sig(sig_max))
        if not (isfin(sig_drop) and sig_drop > 2):
            why.append("W(1) below W(X_max) by only %s" % f_sig(sig_drop) if isfin(sig_drop) else "no X = 1")
        if 1.0 not in d and 0.0 not in [x for x in A.xs() if isfin(A.ens("real", x, "W")[0])]:
            why.append("no X = 0")
        verdict = "not resolved (%s)" % "; ".join(why)
    rows = [[lab, "max near X = 0.5; W(1) < W(0.5)", ours, verdict]]
    v2, s2 = coefficient_verdict(dm, em, PAPER_DW_MAX)
    rows.append([lab2, "+22 %", "%s at X = %g" % (f_pct(dm, em), xm),
                 v2 if v2 == NO_DATA else "%s (%s from +22 %%)" % (v2, f_sig(s2))])
    return rows, d


def claim_Rc(A):
    d = delta_series(A, "real", "R_c")
    lab = "R_c moves inward by up to ~2 % (non-monotonic)"
    if not d:
        return [[lab, "−2 %", "—", NO_DATA]]
    xm = min(d, key=lambda x: d[x][0])
    dm, em = d[xm]
    d1 = d.get(1.0, (NAN, NAN))
    ours = "min ΔR_c = %s at X = %g; R_c(1)/R_c(0) − 1 = %s" % (f_pct(dm, em), xm, f_pct(*d1))
    inward = n_sigma(dm, em)
    v, s = coefficient_verdict(dm, em, PAPER_DRC_MIN)
    if v == NO_DATA:
        verdict = v
    elif v == "yes" and inward < -2:
        verdict = "yes (inward by %s, %s from −2 %%)" % (f_sig(inward), f_sig(s))
    elif v == "no":
        verdict = "no (%s from −2 %%; inward by %s)" % (f_sig(s), f_sig(inward))
    else:
        verdict = "not resolved (%s from −2 %%, inward by only %s)" % (f_sig(s), f_sig(inward))
    return [[lab, "−2 %", ours, verdict]]


def slope_of(A, case, q):
    """Weighted straight-line fit of the ensemble q(X) of a case (m per unit X)."""
    xs, ys, es = [], [], []
    for X in A.xs():
        v, e = A.ens(case, X, q)
        if isfin(v, e) and e > 0:
            xs.append(X)
            ys.append(v)
            es.append(e)
    return weighted_line_fit(xs, ys, es)


def f_slope(f):
    if not f["ok"]:
        return "—"
    s = "%s mm per unit X" % f_mm(f["c1"], f["c1_err"], sign=True)
    if f["dof"] > 0:
        s += " (%d X, χ²/dof = %.1f)" % (f["n"], f["chi2"] / f["dof"])
    else:
        s += " (%d X)" % f["n"]
    return s


def claim_slopes(A):
    rows = []
    for case in E_FIXED:
        for q, want, what in (("W", -1, "W decreases"), ("R_c", -1, "R_c moves inward")):
            f = slope_of(A, case, q)
            lab = "E fixed (%s): %s with X" % (case, what)
            if not f["ok"]:
                rows.append([lab, "slope < 0", "—", NO_DATA])
                continue
            v, t = sign_verdict(f["c1"], f["c1_err"], want)
            rows.append([lab, "slope < 0", f_slope(f), "%s (slope/err = %+.1f)" % (v, t)])
    for case in MU_FIXED:
        f = slope_of(A, case, "W")
        lab = "μ fixed (%s): W increases with X" % case
        if not f["ok"]:
            rows.append([lab, "slope > 0", "—", NO_DATA])
        else:
            v, t = sign_verdict(f["c1"], f["c1_err"], +1)
            rows.append([lab, "slope > 0", f_slope(f), "%s (slope/err = %+.1f)" % (v, t)])
        f = slope_of(A, case, "R_c")
        lab = "μ fixed (%s): R_c barely changes" % case
        R0, _ = A.ens(case, 0.0, "R_c")
        if not f["ok"]:
            rows.append([lab, "|slope| < 1 % of R_c(0), or 0", "—", NO_DATA])
            continue
        t = n_sigma(f["c1"], f["c1_err"])
        rel = abs(f["c1"] / R0) if isfin(R0) and R0 != 0 else NAN
        small = isfin(rel) and rel < 0.01
        zero = isfin(t) and abs(t) <= 2
        ours = f_slope(f) + (", |slope|/R_c(0) = %.1f %%" % (100 * rel) if isfin(rel) else "")
        if small or zero:
            v = "yes (%s)" % ("; ".join(x for x in (
                "|slope| < 1 % of R_c(0)" if small else "", "consistent with 0 (%s)" % f_sig(t) if zero else "") if x))
        elif not isfin(t):
            v = NO_DATA
        else:
            v = "no (|slope| = %.1f %% of R_c(0) per unit X, %s from 0)" % (100 * rel, f_sig(t)) if isfin(rel) \
                else "no (%s from 0)" % f_sig(t)
        rows.append([lab, "|slope| < 1 % of R_c(0), or 0", ours, v])
    return rows


STEADY_Q = (("W", "W"), ("R_c", "R_c"), ("mu", "μ"), ("z_A_minus_z_B", "z_A − z_B"))


def steady_table(A):
    """{q: {X: steady_lambda result}} for the real case."""
    out = {}
    for q, _ in STEADY_Q:
        out[q] = {}
        for X in A.xs():
            series = []
            for r in A.runs("real", X):
                s = evolution_series(r, q)
                if s is not None:
                    series.append((s[1], s[2]))
            if series:
                out[q][X] = steady_lambda(series)
    return out


def claim_steady(A, st):
    rows = []
    for q, name in STEADY_Q:
        lab = "steady state after λ ≈ 20–30: %s" % name
        res = {X: r for X, r in st.get(q, {}).items() if r["n_runs"] > 0 and isfin(r["plateau"])}
        if not res:
            rows.append([lab, "λ ≤ 30", "—", NO_DATA])
            continue
        never = [X for X, r in res.items() if not isfin(r["lambda"])]
        lams = {X: r["lambda"] for X, r in res.items() if isfin(r["lambda"])}
        parts = ["X=%g: %s" % (X, f_lam(r["lambda"]) if isfin(r["lambda"]) else "none") for X, r in sorted(res.items())]
        if never:
            ours = "no steady window for X = %s; " % ", ".join("%g" % x for x in never)
            v = "no (never within 2σ of the λ ≥ 80 plateau for X = %s)" % ", ".join("%g" % x for x in never)
        else:
            ours = ""
        if lams:
            xm = max(lams, key=lambda x: lams[x])
            ours += "largest λ = %s rad (X = %g); per X: %s" % (f_lam(lams[xm]), xm, ", ".join(parts))
            if not never:
                v = ("yes" if lams[xm] <= 30 + 1e-9 else "no") + " (largest over X = %s rad)" % f_lam(lams[xm])
        else:
            ours += "per X: " + ", ".join(parts)
        rows.append([lab, "λ ≤ 30", ours, v])
    return rows


def claim_segregation(A):
    rows = []
    for q, paper, name in (("z_A_minus_z_B", PAPER_DZ, "A lower than B: z_A − z_B"),
                           ("r_A_minus_r_B", PAPER_DR, "A further in than B: r_A − r_B")):
        vals = [A.ens("real", X, q) for X in MIXED_X]
        m, e, n = mean_of_points([v for v, _ in vals], [x for _, x in vals])
        lab = "segregation weak; %s (mean over X = 0.05–0.85)" % name
        if n == 0:
            rows.append([lab, "%.1f mm" % (paper * 1e3), "—", NO_DATA])
            continue
        v, s = coefficient_verdict(m, e, paper)
        weak = abs(m) < MEAN_DIAMETER
        rows.append([lab, "%.1f mm" % (paper * 1e3), "%s mm (%d X)" % (f_mm(m, e), n),
                     "%s (%s from the paper; %s one particle diameter)" % (v, f_sig(s), "below" if weak else "not below")])
    return rows


def top_valid_rc(runs):
    """R_c at each run's highest valid height of profile.csv (block s.e.,
    else fit error), pooled over runs. Returns (R_c, err, mean z, n)."""
    vals, errs, zs = [], [], []
    for r in runs:
        p = r.profile()
        if p is None:
            continue
        ok = np.where((p["valid"] > 0.5) & np.isfinite(p["R_c"]))[0]
        if ok.size == 0:
            continue
        i = ok[np.argmax(p["z"][ok])]
        e = p["R_c_be"][i] if isfin(p["R_c_be"][i]) else p["R_c_err"][i]
        vals.append(p["R_c"][i])
        errs.append(e)
        zs.append(p["z"][i])
    m, e, n = pool_runs(vals, errs)
    return m, e, (float(np.mean(zs)) if zs else NAN), n


def claim_fenistein(A):
    lab = "surface centre 1 − R_c/R_s ≈ (H/R_s)^{5/2}, X = 0"
    runs = A.runs("real", 0.0)
    H, eH = A.ens("real", 0.0, "H")
    Rs = NAN
    for r in runs:
        Rs = r.split_radius
        if isfin(Rs):
            break
    pred, epred = fenistein_rc(H, eH, Rs)
    if not isfin(pred):
        return [[lab + " (highest valid height)", "—", "—", NO_DATA], [lab + " (z_top)", "—", "—", NO_DATA]]
    ptxt = "R_c = %s mm (H = %s mm, R_s = %.1f mm)" % (f_mm(pred, epred), f_mm(H, eH), Rs * 1e3)
    rows = []
    rc, erc, zt, n = top_valid_rc(runs)
    for where, (v, e) in (("highest valid height, z = %.1f mm" % (zt * 1e3) if isfin(zt) else "highest valid height",
                           (rc, erc)), ("z_top", A.ens("real", 0.0, "R_c"))):
        if not isfin(v):
            rows.append(["%s (%s)" % (lab, where), ptxt, "—", NO_DATA])
            continue
        dv, de = difference(v, e, pred, epred)
        s = n_sigma(dv, de)
        verdict = ("yes" if abs(s) <= 2 else "no") if isfin(s) else NO_DATA
        rows.append(["%s (%s)" % (lab, where), ptxt, "%s mm (our − predicted = %s mm)" % (f_mm(v, e), f_mm(dv, de, True)),
                     verdict if verdict == NO_DATA else "%s (%s)" % (verdict, f_sig(s))])
    return rows


def section_claims(A, st):
    rows = claim_mu(A)
    wrows, dW = claim_W(A)
    rows += wrows
    rows += claim_Rc(A)
    rows += claim_slopes(A)
    rows += claim_steady(A, st)
    rows += claim_segregation(A)
    rows += claim_fenistein(A)
    out = ["### Claims (SPEC §8)", "",
           "Verdicts: a paper number agrees if within 2 errors, disagrees if more than 3 errors away, "
           "else not resolved; a trend's sign needs 2σ. Errors: the ensemble err of study_results.json "
           "(seeds pooled: max of the propagated block errors and the run scatter); a point of one run "
           "adds in quadrature the realisation spread σ_R that its blocks cannot see, measured on the "
           "real case's seeds (%s): W %s, R_c %s, μ %s, z_A − z_B %s, r_A − r_B %s."
           % (getattr(A, "floor_note", "this study's"), f_mm(A.realisation_sd("W")) + " mm",
              f_mm(A.realisation_sd("R_c")) + " mm", f_mu(A.realisation_sd("mu")),
              f_mm(A.realisation_sd("z_A_minus_z_B")) + " mm", f_mm(A.realisation_sd("r_A_minus_r_B")) + " mm"), "",
           md_table(["paper claim", "paper", "shearzone ± error", "agrees within error"], rows), ""]
    # steady detail
    xs = A.xs()
    if any(st.get(q) for q, _ in STEADY_Q):
        out += ["Steady λ per X (real case, seeds pooled; rule: λ before 80 is cut into disjoint 10-rad segments "
                "of four 2.5-rad windows; the steady λ is the start of the first segment from which every later "
                "segment's mean lies within 2 combined σ of the λ 80–100 plateau; 80 means the segment λ 70–80 "
                "still misses it):", ""]
        hdr = ["quantity"] + ["X = %g" % X for X in xs] + ["plateau (λ ≥ 80), X = 0.5"]
        trows = []
        for q, name in STEADY_Q:
            row = [name]
            for X in xs:
                r = st.get(q, {}).get(X)
                row.append("—" if r is None or not isfin(r["plateau"]) else
                           (f_lam(r["lambda"]) if isfin(r["lambda"]) else "none"))
            r = st.get(q, {}).get(0.5)
            fmt = f_mu if q == "mu" else f_mm
            row.append("—" if r is None else fmt(r["plateau"], r["plateau_err"]) + ("" if q == "mu" else " mm"))
            trows.append(row)
        out += [md_table(hdr, trows), "",
                "A late steady λ means a long transient (a drift, as the segregation's) or a false alarm: "
                "with six or seven segments tested at 2σ each, a steady series fails one of them by chance "
                "about a quarter of the time; steady_state.png tells which.", ""]
    return "\n".join(out)


def seeds_label(n):
    return "%d seed%s" % (n, "" if n == 1 else "s")


def full_cell_main(runs, q):
    """The full cell's main window (lambda 25-40) for quantity q: one seed's
    value ± block error, or several seeds pooled as the ensemble (pool_runs).
    No realisation floor is added: the wedge seeds' spread does not apply to
    a cell of 12 times more particles. Returns (mean, err, n)."""
    vk, bk, fk = ENSEMBLE_Q[q]
    vals = [r.value(vk, (bk, fk)) for r in runs]
    return pool_runs([v[0] for v in vals], [v[1] for v in vals])


def section_wedge_full(A, F, W40=None):
    out = ["### Reduced setting against the full cell", ""]
    if F is None:
        warn("no full-cell archive: section skipped")
        return "\n".join(out + [NO_DATA + ": no archive protocol-full.", ""])
    # Like for like: the same window (lambda 25-40, 450 samples, 5 blocks) in
    # both settings (configs/study-protocol-wedge40.toml).
    main_ok = []
    if W40 is not None:
        out += ["**Main windows, λ 25–40 in both** (the wedge: configs/study-protocol-wedge40.toml, seeds pooled "
                "as the ensemble; the full cell: its main window ± block error):", ""]
        rows = []
        for X in (0.5, 0.0):
            full = F.runs("real", X)
            for q, name, fmt in (("W", "W at z_top [mm]", f_mm), ("R_c", "R_c at z_top [mm]", f_mm), ("mu", "μ", f_mu)):
                wv, we = W40.ens("real", X, q)
                fv, fe, fn = full_cell_main(full, q)
                d, de = difference(wv, we, fv, fe)
                sg = n_sigma(d, de)
                if isfin(sg):
                    main_ok.append(abs(sg) <= 2)
                rows.append(["X = %g: %s" % (X, name),
                             "%s (%d seeds)" % (fmt(wv, we), W40.ens_runs("real", X)) if isfin(wv) else NO_DATA,
                             "%s (%s)" % (fmt(fv, fe), seeds_label(fn)) if isfin(fv) else NO_DATA,
                             ("%+.1f" % sg) if isfin(sg) else NO_DATA])
        out += [md_table(["quantity", "wedge, λ 25–40", "full cell, λ 25–40", "difference / combined error"], rows), ""]
        if main_ok:
            out += ["**Main windows: the wedge is %sfaithful within 2 combined σ** (%d of %d comparisons within 2σ)."
                    % ("" if all(main_ok) else "not ", sum(main_ok), len(main_ok)), ""]
    out += ["**2.5-rad windows**, for the protocol runs (λ to 100) against the full cell:", ""]
    out += ["Mean ± s.e. of the 2.5-rad evolution windows with λ_begin in [25, 37.5] (λ 25–40) in both; "
            "wedge: per seed, then pooled like the ensemble; full cell: its windows. Last column: the full "
            "cell's main window (λ 25–40) ± block error.", ""]
    faithful = []
    for X in (0.5, 0.0):
        full = F.runs("real", X)
        wedge = A.runs("real", X)
        out.append("**X = %g** (wedge: %d seed%s; full cell: %s)" % (X, len(wedge), "" if len(wedge) == 1 else "s",
                                                                   seeds_label(len(full)) if full else "no run"))
        out.append("")
        rows = []
        for q, name, fmt in (("W", "W at z_top [mm]", f_mm), ("R_c", "R_c at z_top [mm]", f_mm), ("mu", "μ", f_mu)):
            per = [evolution_window_mean(r, q, 25.0, 37.5) for r in wedge]
            wv, we, wn = pool_runs([p[0] for p in per], [p[1] for p in per])
            fper = [evolution_window_mean(r, q, 25.0, 37.5) for r in full]
            fv, fe, fn = pool_runs([p[0] for p in fper], [p[1] for p in fper])
            d, de = difference(wv, we, fv, fe)
            s = n_sigma(d, de)
            if isfin(s):
                faithful.append(abs(s) <= 2)
            mv, me, mn = full_cell_main(full, q)
            rows.append([name, "%s (%d seeds)" % (fmt(wv, we), wn) if wn else NO_DATA,
                         "%s (%s)" % (fmt(fv, fe), seeds_label(fn)) if fn else NO_DATA,
                         ("%+.1f" % s) if isfin(s) else NO_DATA, fmt(mv, me) if isfin(mv) else "—"])
        out += [md_table(["quantity", "wedge (seeds)", "full cell (2.5-rad windows)", "difference / combined error",
                          "full cell, main window"], rows), ""]
    if faithful:
        out.append("2.5-rad windows: the wedge is %sfaithful within 2 combined σ for every quantity (%d of %d "
                   "comparisons within 2σ)." % ("" if all(faithful) else "not ", sum(faithful), len(faithful)))
    else:
        out.append("Wedge against full cell: " + NO_DATA + ".")
    out.append("")
    return "\n".join(out)


def section_An(A, R):
    out = ["### A_n choice", ""]
    if R is None:
        warn("no restitution archive: section skipped")
        return "\n".join(out + [NO_DATA + ": no archive protocol-restitution.", ""])
    out += ["Default A_n = 4.1e-6 s (main archive, real case ensemble) against A_n calibrated to e = 0.7 "
            "(protocol-restitution, one seed: main-window value ± block error, with the realisation spread σ_R "
            "of the main archive added in quadrature, as for every single-run point).", ""]
    rows = []
    chi = {}
    xs = (0.0, 0.5, 0.75, 1.0)
    for X in xs:
        pm = PAPER_MU0 + PAPER_A * X * X
        row = ["%g" % X, "%.3f" % pm]
        for arch in (A, R):
            m, e = arch.ens("real", X, "mu")
            w, ew = arch.ens("real", X, "W")
            row += [f_mu(m, e), f_mm(w, ew)]
            chi.setdefault(id(arch), ([], [], []))
            chi[id(arch)][0].append(m)
            chi[id(arch)][1].append(e)
            chi[id(arch)][2].append(pm)
        rows.append(row)
    dws = []
    for arch in (A, R):
        w0, e0 = arch.ens("real", 0.0, "W")
        w5, e5 = arch.ens("real", 0.5, "W")
        dws.append(ratio(w5, e5, w0, e0))
    rows.append(["W(0.5)/W(0)", "1.22 (paper)"] + sum(([("—"), "%.3f ± %.3f" % d if isfin(d[0]) else "—"]
                                                      for d in dws), []))
    out += [md_table(["X", "paper μ", "μ, default A_n", "W [mm], default A_n", "μ, e = 0.7", "W [mm], e = 0.7"],
                     rows), ""]
    # Only the X values both settings have, so that the two chi^2 count the same points.
    both = [i for i in range(len(chi[id(A)][0]))
            if isfin(chi[id(A)][0][i], chi[id(A)][1][i], chi[id(R)][0][i], chi[id(R)][1][i])]
    c_def, n_def = chi2_against(*([lst[i] for i in both] for lst in chi[id(A)]))
    c_res, n_res = chi2_against(*([lst[i] for i in both] for lst in chi[id(R)]))
    if isfin(c_def) and isfin(c_res):
        closer = "The default A_n" if c_def < c_res else "A_n calibrated to e = 0.7"
        wtxt = []
        for lab, d in (("default", dws[0]), ("e = 0.7", dws[1])):
            if isfin(d[0]):
                wtxt.append("%s %s σ from 1.22" % (lab, "%.1f" % abs(n_sigma(d[0], d[1], 1.22))
                                                 if isfin(n_sigma(d[0], d[1], 1.22)) else "?"))
        out.append("**%s is closer to the paper's μ(X)** at the X values both have (%s): χ² against "
                   "0.14 + 0.18 X² = %.1f (%d points) for the default A_n and %.1f (%d points) for e = 0.7%s." % (
                       closer, ", ".join("%g" % xs[i] for i in both), c_def, n_def, c_res, n_res,
                       ("; W(0.5)/W(0): " + ", ".join(wtxt)) if wtxt else ""))
    else:
        out.append("A_n choice: " + NO_DATA + " (μ missing for one of the two settings).")
    out.append("")
    return "\n".join(out)


def section_numbers(A):
    out = ["### All numbers", "",
           "Ensemble per (material case, X) from study_results.json: mean ± err (seeds pooled). ΔW, ΔR_c: "
           "relative to X = 0 of the same case, first-order propagated errors.", ""]
    hdr = ["X", "runs", "H [mm]", "W [mm]", "ΔW vs X=0", "R_c [mm]", "ΔR_c vs X=0", "μ", "z_A − z_B [mm]",
           "r_A − r_B [mm]"]
    for case in [c for c in CASES if c in A.cases()] + [c for c in A.cases() if c not in CASES]:
        out.append("**%s**" % case)
        out.append("")
        W0 = A.ens(case, 0.0, "W")
        R0 = A.ens(case, 0.0, "R_c")
        rows = []
        for X in A.xs():
            n = A.ens_runs(case, X)
            if n == 0:
                rows.append([f_x(X), "0", NO_DATA] + [""] * 7)
                continue
            W, R = A.ens(case, X, "W"), A.ens(case, X, "R_c")
            rows.append([f_x(X), str(n), f_mm(*A.ens(case, X, "H")), f_mm(*W),
                         f_pct(*ratio_minus_one(W[0], W[1], *W0)) if X != 0 else "—",
                         f_mm(*R), f_pct(*ratio_minus_one(R[0], R[1], *R0)) if X != 0 else "—",
                         f_mu(*A.ens(case, X, "mu")), f_mm(*A.ens(case, X, "z_A_minus_z_B")),
                         f_mm(*A.ens(case, X, "r_A_minus_r_B"))])
        out += [md_table(hdr, rows), ""]
    out += ["**Fits of μ(X)** (study_results.json `fits`, weighted by the ensemble errors)", ""]
    rows = []
    for case in A.cases():
        f = A.fits.get(case)
        if not f:
            rows.append([case, "—", NO_DATA, "", "", ""])
            continue
        ok = f.get("ok") and isfin(f.get("mu_0"))
        rows.append([case, f.get("model", "?"), f_mu(f.get("mu_0"), f.get("mu_0_err")) if ok else NO_DATA,
                     f_mu(f.get("a"), f.get("a_err")) if ok else "",
                     ("%.2f / %s" % (fnum(f.get("chi2")), f.get("dof"))) if ok and isfin(f.get("chi2")) else "",
                     str(f.get("n_points", "")) + ((" (" + f["note"] + ")") if f.get("note") else "")])
    out += [md_table(["case", "model", "μ_0", "a", "χ² / dof", "points"], rows), ""]
    return "\n".join(out)


FIGURE_NAMES = ("omega_maps", "omega_profiles_X0.5", "strain_rate_X0.5", "band_vs_height", "width_vs_height",
                "W_Rc_real", "W_Rc_cases", "mu", "segregation", "steady_state", "steady_state_cases",
                "wedge_vs_full")


def build_report(A, F, R, figdir_rel, W40=None):
    st = steady_table(A)
    n_fin = len({r.dir for r in A.runs_all})
    head = ["<!-- written by scripts/protocol_report.py; do not edit by hand -->", "",
            "Protocol study (`%s`): %d finished runs%s. Lengths in mm, μ to 3 decimals, every number ± its "
            "error." % (os.path.basename(A.path), n_fin,
                        ", study %s" % A.study.get("name") if A.study.get("name") else ""), ""]
    figs = [n for n in FIGURE_NAMES if os.path.isfile(os.path.join(A.path, "figures", n + ".png"))]
    if figs:
        head += ["Figures: " + ", ".join("[%s](%s/%s.png)" % (n, figdir_rel, n) for n in figs) + ".", ""]
    parts = [section_claims(A, st), section_wedge_full(A, F, W40), section_An(A, R), section_numbers(A)]
    return "\n".join(head) + "\n" + "\n".join(parts)


def splice(path, text):
    """Replace the text between the marker lines of `path` (when it has both)."""
    if not os.path.isfile(path):
        return False
    with open(path) as f:
        lines = f.read().split("\n")
    try:
        b = next(i for i, l in enumerate(lines) if l.strip() == MARK_BEGIN)
        e = next(i for i, l in enumerate(lines) if l.strip() == MARK_END and i > b)
    except StopIteration:
        warn("%s has no %s ... %s markers: left alone" % (path, MARK_BEGIN, MARK_END))
        return False
    new = lines[:b + 1] + text.rstrip("\n").split("\n") + lines[e:]
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(new))
    os.replace(tmp, path)
    print("%s: spliced the report into %s" % (PROG, path))
    return True


def guarded(name, fn, *args):
    try:
        fn(*args)
    except Exception as e:  # one figure's failure must not stop the others
        plt.close("all")
        tb = traceback.extract_tb(e.__traceback__)[-1]
        warn("%s failed: %s: %s (line %d)" % (name, type(e).__name__, e, tb.lineno))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("archive", help="study archive directory (docs/results/protocol)")
    ap.add_argument("--no-figures", action="store_true", help="tables only")
    args = ap.parse_args(argv)
    try:
        A = Archive.load(args.archive, "main", required=True)
    except RuntimeError as e:
        print("%s: error: %s" % (PROG, e), file=sys.stderr)
        return 1
    parent = os.path.dirname(os.path.abspath(args.archive.rstrip("/")))
    F = Archive.load(os.path.join(parent, "protocol-full"), "full-cell")
    W40 = Archive.load(os.path.join(parent, "protocol-wedge40"), "wedge, lambda 25-40")
    if W40 is not None:
        A.floor_fallback = W40
    R = Archive.load(os.path.join(parent, "protocol-restitution"), "restitution")
    if R is not None:
        R.floor_fallback = A  # one seed per X: the main archive's realisation spread
    if not A.runs_all:
        warn("%s has no finished runs" % args.archive)
    figdir = os.path.join(A.path, "figures")
    if not args.no_figures:
        os.makedirs(figdir, exist_ok=True)
        style()
        guarded("omega_maps", fig_omega_maps, A, figdir)
        guarded("omega_profiles_X0.5", fig_omega_profiles, A, figdir)
        guarded("strain_rate_X0.5", fig_strain_rate, A, figdir)
        guarded("band_vs_height", fig_band_vs_height, A, figdir)
        guarded("W_Rc_real", fig_W_Rc_real, A, figdir)
        guarded("W_Rc_cases", fig_W_Rc_cases, A, figdir)
        guarded("mu", fig_mu, A, figdir)
        guarded("segregation", fig_segregation, A, figdir)
        guarded("steady_state", fig_steady_state, A, figdir)
        if F is not None:
            guarded("wedge_vs_full", fig_wedge_vs_full, A, F, figdir)
    report_path = os.path.join(A.path, "report.md")
    text = build_report(A, F, R, "figures", W40)
    with open(report_path + ".tmp", "w") as f:
        f.write(text)
    os.replace(report_path + ".tmp", report_path)
    print("%s: wrote %s" % (PROG, report_path))
    results_md = os.path.normpath(os.path.join(A.path, "..", "..", "RESULTS.md"))
    if os.path.isfile(results_md):
        rel = os.path.relpath(figdir, os.path.dirname(results_md))
        splice(results_md, build_report(A, F, R, rel, W40))
    return 0


if __name__ == "__main__":
    sys.exit(main())
