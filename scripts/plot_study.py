#!/usr/bin/python3
"""Figures of a shearzone study (docs/study.md, "Studies").

    plot_study.py STUDY_DIR [--case real] [--x 0 0.5 1]

Reads STUDY_DIR/study_results.json (written by 'shearzone study ... --collect')
and, for the profile and map figures, the case directories' results.json,
profile.csv and fields.csv. Writes STUDY_DIR/figures/<name>.png and .pdf:

    W_Rc_real       W(X) and R_c(X) at z_top, real case
    W_Rc_cases      the same for every material case
    mu              mu(X) for every case with the fits of SPEC §7
    band_profiles   W/W_top vs z/H and R_c/R_s vs z/R_s for X = 0, 0.5, 1
    omega_maps      omega/omega_o over (r, z) for X = 0, 0.5, 1 side by side

Several seeds at one (case, X) are averaged (error: standard error of the
mean, or the fit error for a single seed); with sweeps, only the first value
of every sweep axis is drawn. Missing cases or files are skipped with a
warning; the other figures are still made.
"""
import argparse
import csv
import json
import math
import os
import re
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CASES = ("real", "E_soft_mu_real", "E_hard_mu_real", "E_real_mu_soft", "E_real_mu_hard")
CASE_LABEL = {
    "real": "real",
    "E_soft_mu_real": r"$E_\mathrm{soft}$, $\mu_\mathrm{real}$",
    "E_hard_mu_real": r"$E_\mathrm{hard}$, $\mu_\mathrm{real}$",
    "E_real_mu_soft": r"$E_\mathrm{real}$, $\mu_\mathrm{soft}$",
    "E_real_mu_hard": r"$E_\mathrm{real}$, $\mu_\mathrm{hard}$",
}
CASE_STYLE = {
    "real": ("k", "o"),
    "E_soft_mu_real": ("tab:blue", "s"),
    "E_hard_mu_real": ("tab:red", "D"),
    "E_real_mu_soft": ("tab:green", "v"),
    "E_real_mu_hard": ("tab:orange", "^"),
}
X_COLORS = ("tab:blue", "tab:purple", "tab:red", "tab:green", "tab:orange")


def warn(msg):
    print("plot_study: warning: " + msg, file=sys.stderr)


def style():
    plt.rcParams.update({
        "font.size": 9, "axes.labelsize": 9, "axes.titlesize": 9, "legend.fontsize": 7.5,
        "xtick.labelsize": 8, "ytick.labelsize": 8, "xtick.direction": "in", "ytick.direction": "in",
        "xtick.top": True, "ytick.right": True, "axes.linewidth": 0.8, "lines.linewidth": 1.2,
        "savefig.dpi": 300, "figure.dpi": 100, "pdf.fonttype": 42,
    })


def save(fig, outdir, name):
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(outdir, name + "." + ext), bbox_inches="tight")
    plt.close(fig)
    print("plot_study: wrote figures/%s.png, .pdf" % name)


def fnum(x):
    try:
        x = float(x)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def get(d, *keys):
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


_HEADER = re.compile(r"^\s*([^\[\]]+?)\s*(?:\[(.*)\])?\s*$")


def read_table(path):
    """CSV with a header 'name[unit],...' -> {name: float array}."""
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        raise ValueError("empty file")
    names = []
    for h in rows[0]:
        m = _HEADER.match(h)
        names.append(m.group(1) if m else h)
    cols = {n: [] for n in names}
    for row in rows[1:]:
        if row:
            for n, v in zip(names, row):
                cols[n].append(v)
    out = {}
    for n, vals in cols.items():
        try:
            out[n] = np.array([float(v) for v in vals])
        except ValueError:
            out[n] = np.array(vals)
    return out


# ---------------------------------------------------------------- study data

class Study:
    def __init__(self, study_dir):
        self.dir = study_dir
        with open(os.path.join(study_dir, "study_results.json")) as fh:
            self.doc = json.load(fh)
        rows = self.doc.get("cases", [])
        # With sweeps, draw the first value of every axis only.
        self.sweep0 = rows[0].get("sweep", {}) if rows else {}
        first = {k: v for k, v in self.sweep0.items()}
        self.rows = [r for r in rows if r.get("sweep", {}) == first]
        if len(self.rows) < len(rows):
            warn("the study has sweeps: figures show only %s" %
                 ", ".join("%s = %s" % (k, " ".join(v)) for k, v in first.items()))
        self.fits = [f for f in self.doc.get("fits", []) if f.get("sweep", {}) == first]
        self.finished = [r for r in self.rows if r.get("status") == "finished"]
        n_missing = len(self.rows) - len(self.finished)
        if n_missing:
            warn("%d of %d cases are not finished: they are left out" % (n_missing, len(self.rows)))

    def cases(self):
        present = {r["case"] for r in self.finished}
        return [c for c in CASES if c in present] + sorted(present - set(CASES))

    def series(self, case, *path):
        """(X, value, err) over X for one case, seeds averaged; path into a row,
        the error under the same path with '_err' appended to the last key."""
        by_x = {}
        for r in self.finished:
            if r["case"] != case:
                continue
            v = fnum(get(r, *path))
            e = fnum(get(r, *(path[:-1] + (path[-1] + "_err",))))
            if v is None:
                continue
            by_x.setdefault(r["X"], []).append((v, e))
        xs, vs, es = [], [], []
        for x in sorted(by_x):
            pts = by_x[x]
            vals = np.array([p[0] for p in pts])
            if len(pts) == 1:
                err = pts[0][1]
            else:
                err = float(np.std(vals, ddof=1) / math.sqrt(len(vals)))
            xs.append(x)
            vs.append(float(vals.mean()))
            es.append(err if err is not None else np.nan)
        return np.array(xs), np.array(vs), np.array(es)

    def row(self, case, x):
        """The first finished row of `case` at mixing ratio x (first seed)."""
        for r in self.finished:
            if r["case"] == case and abs(r["X"] - x) < 1e-9:
                return r
        return None

    def case_path(self, row, name):
        return os.path.join(self.dir, row.get("dir", "cases/" + row["name"]), name)

    def load_json(self, row, name):
        p = self.case_path(row, name)
        if not os.path.exists(p):
            warn("%s not found" % p)
            return None
        try:
            with open(p) as fh:
                return json.load(fh)
        except (OSError, ValueError) as e:
            warn("cannot read %s (%s)" % (p, e))
            return None

    def load_table(self, row, name):
        p = self.case_path(row, name)
        if not os.path.exists(p):
            warn("%s not found" % p)
            return None
        try:
            return read_table(p)
        except (OSError, ValueError) as e:
            warn("cannot read %s (%s)" % (p, e))
            return None


def errorbar(ax, x, y, e, color, marker, label, scale=1.0, ls="-"):
    yerr = np.where(np.isfinite(e), e, 0) * scale
    ax.errorbar(x, y * scale, yerr=yerr, fmt=marker, ls=ls, ms=4, lw=0.9, capsize=2, color=color,
                mfc=color, label=label)


def z_top_text(study):
    zs = [fnum(get(r, "shear_band", "z_top")) for r in study.finished]
    zs = [z for z in zs if z is not None]
    return (r" at $z_\mathrm{top}$ = %.1f mm" % (np.median(zs) * 1e3)) if zs else r" at $z_\mathrm{top}$"


# ---------------------------------------------------------------- figures

def fig_w_rc(study, outdir, cases, name):
    fig, (a, b) = plt.subplots(1, 2, figsize=(6.3, 2.7), constrained_layout=True)
    drawn = 0
    for case in cases:
        color, marker = CASE_STYLE.get(case, ("0.3", "x"))
        xw, w, we = study.series(case, "shear_band", "W")
        xr, rc, re_ = study.series(case, "shear_band", "R_c")
        if xw.size:
            errorbar(a, xw, w, we, color, marker, CASE_LABEL.get(case, case), 1e3)
            drawn += 1
        if xr.size:
            errorbar(b, xr, rc, re_, color, marker, CASE_LABEL.get(case, case), 1e3)
    if not drawn:
        plt.close(fig)
        warn("%s: no finished case with shear_band.W: skipped" % name)
        return
    a.set_xlabel(r"$X$")
    a.set_ylabel(r"$W$ [mm]")
    b.set_xlabel(r"$X$")
    b.set_ylabel(r"$R_c$ [mm]")
    for ax in (a, b):
        ax.set_xlim(-0.05, 1.05)
    if len(cases) > 1:
        fig.suptitle("shear band" + z_top_text(study), fontsize=9)
        handles, labels = a.get_legend_handles_labels()
        fig.legend(handles, labels, frameon=False, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=min(5, len(labels)))
    else:
        fig.suptitle(CASE_LABEL.get(cases[0], cases[0]) + " case: shear band" + z_top_text(study), fontsize=9)
    save(fig, outdir, name)


def fig_mu(study, outdir):
    fig, ax = plt.subplots(figsize=(6.3, 3.2), constrained_layout=True)
    xx = np.linspace(0, 1, 101)
    drawn = 0
    for case in study.cases():
        color, marker = CASE_STYLE.get(case, ("0.3", "x"))
        x, mu, e = study.series(case, "friction", "mu")
        if not x.size:
            continue
        label = CASE_LABEL.get(case, case)
        fit = next((f for f in study.fits if f.get("case") == case and f.get("ok")), None)
        if fit:
            mu0, a = fnum(fit.get("mu_0")), fnum(fit.get("a"))
            mu0e, ae = fnum(fit.get("mu_0_err")), fnum(fit.get("a_err"))
            if mu0 is not None and a is not None:
                quad = "X^2" in fit.get("model", "")
                ax.plot(xx, mu0 + a * (xx ** 2 if quad else xx), "-", color=color, lw=1.0)
                pm = lambda v, err: ("%.3f" % v) + (r"$\pm$%.3f" % err if err is not None else "")
                label += r": $\mu$ = %s + (%s) $X%s$" % (pm(mu0, mu0e), pm(a, ae), "^2" if quad else "")
        errorbar(ax, x, mu, e, color, marker, label, ls="none")
        drawn += 1
    if not drawn:
        plt.close(fig)
        warn("mu: no finished case with friction.mu: skipped")
        return
    # SPEC §8 / paper: mu = 0.14 + 0.18 X^2 for the real case.
    ax.plot(xx, 0.14 + 0.18 * xx ** 2, "--", color="0.6", lw=1.0, label=r"paper, real: $\mu$ = 0.14 + 0.18 $X^2$")
    ax.set_xlabel(r"$X$")
    ax.set_ylabel(r"macroscopic friction $\mu$")
    ax.set_xlim(-0.05, 1.05)
    ax.legend(frameon=False, loc="upper left", bbox_to_anchor=(1.01, 1.0), title="points: data, lines: fits",
              title_fontsize=7.5)
    save(fig, outdir, "mu")


def valid_profile(prof):
    need = ("z", "R_c", "W", "valid")
    if prof is None or not all(k in prof and prof[k].dtype.kind in "fi" for k in need):
        return None
    ok = (prof["valid"] > 0.5) & np.isfinite(prof["R_c"]) & np.isfinite(prof["W"])
    return {k: v[ok] for k, v in prof.items() if v.dtype.kind in "fi"}


def fig_band_profiles(study, outdir, case, xs):
    fig, (a, b) = plt.subplots(1, 2, figsize=(6.3, 2.8), constrained_layout=True)
    drawn = 0
    Rs_any = H_any = None
    for k, x in enumerate(xs):
        row = study.row(case, x)
        if row is None:
            warn("band_profiles: no finished %s case at X = %g: skipped" % (case, x))
            continue
        vp = valid_profile(study.load_table(row, "profile.csv"))
        H, Rs = fnum(row.get("filling_height")), fnum(row.get("split_radius"))
        if vp is None or vp["z"].size == 0 or not H or not Rs:
            warn("band_profiles: %s has no valid profile rows, H or R_s: skipped" % row["name"])
            continue
        W_top = fnum(get(row, "shear_band", "W")) or float(np.interp(0.8 * H, vp["z"], vp["W"]))
        color = X_COLORS[k % len(X_COLORS)]
        lab = r"$X$ = %g" % x
        We = vp.get("W_err", np.zeros_like(vp["W"]))
        Re = vp.get("R_c_err", np.zeros_like(vp["R_c"]))
        mk = "osD^v"[k % 5]
        a.errorbar(vp["z"] / H, vp["W"] / W_top, yerr=We / W_top, fmt=mk + "-", ms=2.5, lw=0.8, capsize=1.5,
                   color=color, label=lab)
        b.errorbar(vp["z"] / Rs, vp["R_c"] / Rs, yerr=Re / Rs, fmt=mk + "-", ms=2.5, lw=0.8, capsize=1.5,
                   color=color, label=lab)
        Rs_any, H_any = Rs, H
        drawn += 1
    if not drawn:
        plt.close(fig)
        warn("band_profiles: nothing to draw: skipped")
        return
    a.axhline(1, color="0.6", ls=":", lw=0.8)
    a.set_xlabel(r"$z/H$")
    a.set_ylabel(r"$W/W_\mathrm{top}$")
    a.legend(frameon=False, loc="best", title=CASE_LABEL.get(case, case) + " case", title_fontsize=7.5)
    # Fenistein & van Hecke (2004): surface band centre 1 - R_c/R_s = (H/R_s)^(5/2),
    # for shallow layers (H/R_s up to ~0.6).
    if Rs_any and H_any and H_any / Rs_any <= 0.6:
        b.plot([H_any / Rs_any], [1 - (H_any / Rs_any) ** 2.5], "s", mfc="none", mec="0.3", ms=6,
               label="FvH 2004, surface")
    b.set_xlabel(r"$z/R_s$")
    b.set_ylabel(r"$R_c/R_s$")
    b.legend(frameon=False, loc="best")
    save(fig, outdir, "band_profiles")


class Grid:
    """fields.csv reshaped to 2-D arrays [iz, ir]."""

    def __init__(self, table):
        self.r = np.unique(table["r"])
        self.z = np.unique(table["z"])
        ir = np.searchsorted(self.r, table["r"])
        iz = np.searchsorted(self.z, table["z"])
        self.f = {}
        for name, v in table.items():
            if name in ("r", "z") or v.dtype.kind not in "fi":
                continue
            a = np.full((len(self.z), len(self.r)), np.nan)
            a[iz, ir] = v
            self.f[name] = a


def material_mask(g):
    """Where there is material: density above half its bulk (median) value,
    and no higher than the highest row whose median density passes."""
    rho = g.f["density"]
    pos = rho[np.isfinite(rho) & (rho > 0)]
    if pos.size == 0:
        return np.zeros_like(rho, dtype=bool)
    dense = np.isfinite(rho) & (rho > 0.5 * np.median(pos))
    rows = np.nonzero(np.nanmedian(np.where(np.isfinite(rho), rho, 0), axis=1) > 0.5 * np.median(pos))[0]
    if rows.size:
        dense[rows.max() + 1:, :] = False
    return dense


def fig_omega_maps(study, outdir, case, xs):
    panels = []
    for x in xs:
        row = study.row(case, x)
        if row is None:
            warn("omega_maps: no finished %s case at X = %g: skipped" % (case, x))
            continue
        table = study.load_table(row, "fields.csv")
        if table is None or not all(k in table for k in ("r", "z", "omega", "density")):
            warn("omega_maps: %s has no fields.csv with r, z, omega, density: skipped" % row["name"])
            continue
        res = study.load_json(row, "results.json") or {}
        panels.append((x, row, Grid(table), res))
    if not panels:
        warn("omega_maps: nothing to draw: skipped")
        return
    n = len(panels)
    fig, axes = plt.subplots(1, n, figsize=(2.5 * n + 0.8, 2.3), sharey=True, constrained_layout=True, squeeze=False)
    pc = None
    zmax = 0
    for ax, (x, row, g, res) in zip(axes[0], panels):
        w0 = fnum(get(res, "cell", "omega")) or 0.52
        H = fnum(row.get("filling_height"))
        Rs = fnum(row.get("split_radius"))
        om = np.where(material_mask(g), g.f["omega"] / w0, np.nan)
        pc = ax.pcolormesh(g.r * 1e3, g.z * 1e3, om, shading="nearest", cmap="viridis", vmin=0, vmax=1,
                           rasterized=True)
        vp = valid_profile(study.load_table(row, "profile.csv"))
        if vp is not None and vp["z"].size:
            ax.plot(vp["R_c"] * 1e3, vp["z"] * 1e3, "-", color="w", lw=1.0, label=r"$R_c(z)$")
        if Rs:
            ax.axvline(Rs * 1e3, color="w", ls="--", lw=0.8)
            ax.annotate(r"$R_s$", (Rs * 1e3, 0), xytext=(2, 2), textcoords="offset points", color="w", fontsize=7)
        zmax = max(zmax, (H * 1.15 if H else g.z[-1]) * 1e3)
        ax.set_title(r"$X$ = %g" % x)
        ax.set_xlabel(r"$r$ [mm]")
        h = g.r[1] - g.r[0] if len(g.r) > 1 else 0
        ax.set_xlim((g.r[0] - 0.5 * h) * 1e3, (g.r[-1] + 0.5 * h) * 1e3)
    axes[0][0].set_ylabel(r"$z$ [mm]")
    axes[0][0].set_ylim(0, zmax)
    cb = fig.colorbar(pc, ax=list(axes[0]), pad=0.01, shrink=0.95)
    cb.set_label(r"$\omega/\omega_o$")
    fig.suptitle(CASE_LABEL.get(case, case) + r" case; white: $R_c(z)$, dashed: $R_s$", fontsize=8)
    save(fig, outdir, "omega_maps")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study_dir", help="study directory (holds study_results.json)")
    ap.add_argument("--case", default="real", help="material case of the profile and map figures (default: real)")
    ap.add_argument("--x", type=float, nargs="+", default=[0.0, 0.5, 1.0],
                    help="mixing ratios of the profile and map figures (default: 0 0.5 1)")
    args = ap.parse_args(argv)
    path = os.path.join(args.study_dir, "study_results.json")
    if not os.path.exists(path):
        print("plot_study: %s not found (run 'shearzone study STUDY.toml --collect' first)" % path, file=sys.stderr)
        return 2
    try:
        study = Study(args.study_dir)
    except (OSError, ValueError, KeyError) as e:
        print("plot_study: cannot read %s: %s" % (path, e), file=sys.stderr)
        return 2
    outdir = os.path.join(args.study_dir, "figures")
    os.makedirs(outdir, exist_ok=True)
    style()

    def attempt(name, fn, *a):
        try:
            fn(*a)
        except Exception as e:  # one broken figure must not cost the others
            warn("%s failed: %s: %s" % (name, type(e).__name__, e))
            plt.close("all")

    if not study.finished:
        warn("no finished case: no figures")
        return 0
    if "real" in study.cases():
        attempt("W_Rc_real", fig_w_rc, study, outdir, ["real"], "W_Rc_real")
    else:
        warn("W_Rc_real: no finished real case: skipped")
    attempt("W_Rc_cases", fig_w_rc, study, outdir, study.cases(), "W_Rc_cases")
    attempt("mu", fig_mu, study, outdir)
    attempt("band_profiles", fig_band_profiles, study, outdir, args.case, args.x)
    attempt("omega_maps", fig_omega_maps, study, outdir, args.case, args.x)
    return 0


if __name__ == "__main__":
    sys.exit(main())
