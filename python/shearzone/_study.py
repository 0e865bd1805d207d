"""shearzone.Study: a study directory written by `shearzone study`
(docs/study.md, "Outputs of --collect") and its cases as Runs."""
import functools
import json
import math
import os

import numpy as np

from ._tables import read_table
from ._util import fnum, get
from ._run import MissingOutput, Run

# The paper's material cases (SPEC §5), in the order the figures list them.
CASES = ("real", "E_soft_mu_real", "E_hard_mu_real", "E_real_mu_soft", "E_real_mu_hard")


class Study:
    """A study directory (the one holding study_results.json).

    study.table     study_results.csv as a DataFrame, one row per case in index
                    order (index, name, case, X, seed, sweep labels, status, N_A,
                    N_B, H, R_s, z_top, W, W_err, R_c, R_c_err, r2, band_valid, mu,
                    mu_err, ...); units in .attrs["units"] (SI)
    study.fits      study_fits.csv as a DataFrame (one row per fit)
    study.timing    study_timing.csv as a DataFrame
    study.results   study_results.json as a dict
    study.run(k)    case k (its name, or its index) as a shearzone.Run
    study.run_at(case, X, seed=None)   the first finished case at (case, X)
    """

    def __init__(self, path):
        self.path = os.fspath(path)
        if not os.path.exists(os.path.join(self.path, "study_results.json")):
            raise FileNotFoundError("%s holds no study_results.json (run 'shearzone study STUDY.toml --collect' first)"
                                    % self.path)

    def __repr__(self):
        return "shearzone.Study(%r)" % self.path

    def _csv(self, name):
        p = os.path.join(self.path, name)
        if not os.path.exists(p):
            raise MissingOutput("study %s has no %s" % (self.path, name))
        return read_table(p)

    @functools.cached_property
    def results(self):
        with open(os.path.join(self.path, "study_results.json")) as fh:
            return json.load(fh)

    @functools.cached_property
    def table(self):
        return self._csv("study_results.csv")

    @functools.cached_property
    def fits(self):
        return self._csv("study_fits.csv")

    @functools.cached_property
    def timing(self):
        return self._csv("study_timing.csv")

    @property
    def rows(self):
        """The per-case entries of study_results.json (dicts), in index order."""
        return self.results.get("cases", [])

    @property
    def names(self):
        return [r["name"] for r in self.rows]

    def __len__(self):
        return len(self.rows)

    def _row(self, key):
        for r in self.rows:
            if r["name"] == key or (isinstance(key, (int, np.integer)) and r.get("index") == key):
                return r
        raise KeyError("study %s has no case %r" % (self.path, key))

    def case_dir(self, row):
        return os.path.join(self.path, row.get("dir", "cases/" + row["name"]))

    def run(self, key):
        """Case `key` (name or index) as a Run."""
        return Run(self.case_dir(self._row(key)))

    __getitem__ = run

    def runs(self, finished=True):
        """(row, Run) for every case (finished ones only by default), in index order."""
        return [(r, Run(self.case_dir(r))) for r in self.rows
                if (r.get("status") == "finished" or not finished) and os.path.isdir(self.case_dir(r))]

    def row_at(self, case, X, seed=None, sweep=None):
        """The first finished entry of `case` at mixing ratio X (and seed, and
        sweep values {label: value index} where given), or None."""
        for r in self.rows:
            if r.get("status") != "finished" or r.get("case") != case or abs(r.get("X", -1) - X) > 1e-9:
                continue
            if seed is not None and r.get("seed") != seed:
                continue
            if sweep is not None and r.get("sweep", {}) != sweep:
                continue
            return r
        return None

    def run_at(self, case, X, seed=None, sweep=None):
        r = self.row_at(case, X, seed, sweep)
        return Run(self.case_dir(r)) if r is not None else None

    def cases(self):
        """The material cases with a finished run, the paper's order first."""
        present = {r["case"] for r in self.rows if r.get("status") == "finished"}
        return [c for c in CASES if c in present] + sorted(present - set(CASES))

    def series(self, case, *path, rows=None):
        """(X, value, err) arrays over X for one case, seeds averaged: `path`
        leads into a case entry (e.g. "shear_band", "W"), the error is under
        the same path with "_err" appended to the last key. Several seeds
        give their mean with the standard error of the mean; one seed its own
        error (nan if none)."""
        by_x = {}
        for r in rows if rows is not None else self.rows:
            if r.get("status") != "finished" or r.get("case") != case:
                continue
            v = fnum(get(r, *path))
            e = fnum(get(r, *(path[:-1] + (path[-1] + "_err",))))
            if v is not None:
                by_x.setdefault(r["X"], []).append((v, e))
        xs, vs, es = [], [], []
        for x in sorted(by_x):
            vals = np.array([p[0] for p in by_x[x]])
            err = by_x[x][0][1] if vals.size == 1 else float(np.std(vals, ddof=1) / math.sqrt(vals.size))
            xs.append(x)
            vs.append(float(vals.mean()))
            es.append(err if err is not None else np.nan)
        return np.array(xs), np.array(vs), np.array(es)
