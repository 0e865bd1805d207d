#!/usr/bin/python3
"""Figures of one shearzone run (docs/analysis.md).

    plot_run.py RUN_DIR

Reads RUN_DIR/fields.csv, profile.csv, segregation.csv, timeseries.csv and
results.json, writes RUN_DIR/figures/<name>.png and .pdf:

    omega_map       omega/omega_o over (r, z), R_s and H marked
    omega_profiles  omega(r)/omega_o at several heights with the erf fits
    gamma_dot       strain-rate contours with R_c and R_c +- W
    band_profiles   W/W_top vs z/H and R_c/R_s vs z/R_s
    friction        tau vs P, band-centre points and the fit tau = mu P
    segregation     p(r) and p(z) per species
    timeseries      kinetic energy, torque, mean r and z per species vs lambda

A missing input file (or column) skips the figures that need it with a
warning; the others are still made.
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
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

SPECIES_LABEL = {"A": "A (soft)", "B": "B (hard)"}
SPECIES_COLOR = {"A": "tab:blue", "B": "tab:red"}
FIGURES = ("omega_map", "omega_profiles", "gamma_dot", "band_profiles", "friction", "segregation", "timeseries")


def warn(msg):
    print("plot_run: warning: " + msg, file=sys.stderr)


def style():
    plt.rcParams.update({
        "font.size": 9, "axes.labelsize": 9, "axes.titlesize": 9, "legend.fontsize": 8,
        "xtick.labelsize": 8, "ytick.labelsize": 8, "xtick.direction": "in", "ytick.direction": "in",
        "xtick.top": True, "ytick.right": True, "axes.linewidth": 0.8, "lines.linewidth": 1.2,
        "savefig.dpi": 300, "figure.dpi": 100, "pdf.fonttype": 42,
    })


# ---------------------------------------------------------------- input

_HEADER = re.compile(r"^\s*([^\[\]]+?)\s*(?:\[(.*)\])?\s*$")


def read_table(path):
    """CSV with a header 'name[unit],...' -> ({name: float array}, {name: unit}).
    Non-numeric columns (e.g. 'axis' of segregation.csv) stay strings."""
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        raise ValueError("empty file")
    names, units = [], {}
    for h in rows[0]:
        m = _HEADER.match(h)
        name = m.group(1) if m else h
        names.append(name)
        units[name] = (m.group(2) or "") if m else ""
    cols = {n: [] for n in names}
    for row in rows[1:]:
        if not row:
            continue
        for n, v in zip(names, row):
            cols[n].append(v)
    out = {}
    for n, vals in cols.items():
        try:
            out[n] = np.array([float(v) for v in vals])
        except ValueError:
            out[n] = np.array(vals)
    return out, units


def load(run, name, what):
    path = os.path.join(run, name)
    if not os.path.exists(path):
        warn("%s not found: skipping %s" % (name, what))
        return None
    try:
        if name.endswith(".json"):
            with open(path) as fh:
                return json.load(fh)
        return read_table(path)[0]
    except (OSError, ValueError) as e:
        warn("cannot read %s (%s): skipping %s" % (name, e, what))
        return None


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

    def r_edges_mm(self):
        h = self.r[1] - self.r[0] if len(self.r) > 1 else 0
        return (self.r[0] - 0.5 * h) * 1e3, (self.r[-1] + 0.5 * h) * 1e3

    def has(self, *names):
        return all(n in self.f for n in names)


def get(d, *keys, default=None):
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return default
        d = d[k]
    return d


def fnum(x):
    try:
        x = float(x)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def save(fig, outdir, name):
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(outdir, name + "." + ext), bbox_inches="tight")
    plt.close(fig)
    print("plot_run: wrote figures/%s.png, .pdf" % name)


def material_mask(g):
    """True where there is material: density above half its bulk value (the
    median of the nonzero density), and not above the highest height whose
    median density passes that test. The second condition drops kernel tails
    above the free surface near the axis, where the 1/r of the axisymmetric
    weight inflates them (docs/analysis.md)."""
    rho = g.f["density"]
    pos = rho[np.isfinite(rho) & (rho > 0)]
    if pos.size == 0:
        return np.zeros_like(rho, dtype=bool)
    dense = np.isfinite(rho) & (rho > 0.5 * np.median(pos))
    rows = np.nonzero(np.nanmedian(np.where(np.isfinite(rho), rho, 0), axis=1) > 0.5 * np.median(pos))[0]
    if rows.size:
        dense[rows.max() + 1:, :] = False
    return dense


def erf_profile(r, rc, w):
    return 0.5 - 0.5 * np.array([math.erf((x - rc) / w) for x in np.atleast_1d(r)])


PROFILE_COLUMNS = ("z", "R_c", "R_c_err", "W", "W_err", "r2", "valid")


def valid_rows(prof):
    if prof is None:
        return None
    ok = (prof["valid"] > 0.5) & np.isfinite(prof["R_c"]) & np.isfinite(prof["W"])
    return {k: v[ok] for k, v in prof.items()}


# ---------------------------------------------------------------- figures

def omega_o(g, res):
    w0 = fnum(get(res, "cell", "omega"))
    if w0:
        return w0
    # The core co-rotates with the disk: its angular velocity is omega_o.
    om = g.f["omega"][material_mask(g)]
    om = om[np.isfinite(om)]
    w0 = float(np.percentile(om, 99)) if om.size else 1.0
    warn("results.json has no cell.omega: omega_o = %.4g rad/s taken from the rotating core" % w0)
    return w0 if w0 > 0 else 1.0


def fig_omega_map(g, res, outdir):
    w0 = omega_o(g, res)
    Rs = fnum(get(res, "cell", "split_radius"))
    H = fnum(get(res, "filling_height"))
    om = np.where(material_mask(g), g.f["omega"] / w0, np.nan)
    fig, ax = plt.subplots(figsize=(6.3, 2.6), constrained_layout=True)
    pc = ax.pcolormesh(g.r * 1e3, g.z * 1e3, om, shading="nearest", cmap="viridis", vmin=0, vmax=1, rasterized=True)
    cb = fig.colorbar(pc, ax=ax, pad=0.01)
    cb.set_label(r"$\omega/\omega_o$")
    if Rs:
        ax.axvline(Rs * 1e3, color="w", ls="--", lw=0.9)
        ax.annotate(r"$R_s$", (Rs * 1e3, 0), xytext=(3, 3), textcoords="offset points", color="w", va="bottom")
    if H:
        ax.axhline(H * 1e3, color="0.6", ls=":", lw=0.9)
        ax.annotate(r"$H$", (g.r[0] * 1e3, H * 1e3), xytext=(3, 2), textcoords="offset points", color="0.4", va="bottom")
    ax.set_xlabel(r"$r$ [mm]")
    ax.set_ylabel(r"$z$ [mm]")
    ax.set_xlim(*g.r_edges_mm())
    ax.set_ylim(0, (H * 1.15 if H else g.z[-1]) * 1e3)
    save(fig, outdir, "omega_map")


def fig_omega_profiles(g, res, prof, outdir):
    w0 = omega_o(g, res)
    Rs = fnum(get(res, "cell", "split_radius"))
    vp = valid_rows(prof)
    if vp is None or vp["z"].size == 0:
        warn("no valid shear-band rows: omega_profiles without fits")
    mask = material_mask(g)
    if vp is not None and vp["z"].size:
        picks = np.unique(np.linspace(0, vp["z"].size - 1, min(5, vp["z"].size)).round().astype(int))
        heights = vp["z"][picks]
    else:
        zs = g.z[mask.any(axis=1)]
        heights = zs[np.linspace(0, zs.size - 1, min(5, zs.size)).round().astype(int)] if zs.size else []
    fig, ax = plt.subplots(figsize=(4.2, 3.0), constrained_layout=True)
    cmap = plt.get_cmap("plasma")
    rr = np.linspace(g.r[0], g.r[-1], 400)
    for k, z in enumerate(heights):
        iz = int(np.argmin(np.abs(g.z - z)))
        c = cmap(0.1 + 0.75 * k / max(1, len(heights) - 1))
        sel = mask[iz]
        ax.plot(g.r[sel] * 1e3, g.f["omega"][iz, sel] / w0, "o", ms=2.2, color=c, label=r"$z$ = %.1f mm" % (g.z[iz] * 1e3))
        if vp is not None and vp["z"].size:
            j = int(np.argmin(np.abs(vp["z"] - g.z[iz])))
            if abs(vp["z"][j] - g.z[iz]) < 1e-9 + 0.5 * (g.z[1] - g.z[0] if len(g.z) > 1 else 1):
                ax.plot(rr * 1e3, erf_profile(rr, vp["R_c"][j], vp["W"][j]), "-", color=c, lw=1.0)
    if Rs:
        ax.axvline(Rs * 1e3, color="0.5", ls="--", lw=0.8)
        ax.annotate(r"$R_s$", (Rs * 1e3, 1.02), xytext=(3, 0), textcoords="offset points", color="0.4")
    ax.set_xlabel(r"$r$ [mm]")
    ax.set_ylabel(r"$\omega(r)/\omega_o$")
    ax.set_ylim(-0.05, 1.1)
    ax.legend(loc="lower left", frameon=False, title="points: data, lines: erf fit", title_fontsize=7)
    save(fig, outdir, "omega_profiles")


def fig_gamma_dot(g, res, prof, outdir):
    H = fnum(get(res, "filling_height"))
    gd = np.where(material_mask(g), g.f["gamma_dot"], np.nan)
    fig, ax = plt.subplots(figsize=(6.3, 2.6), constrained_layout=True)
    finite = gd[np.isfinite(gd)]
    vmax = np.percentile(finite, 99.5) if finite.size else 1
    levels = MaxNLocator(nbins=20).tick_values(0, vmax if vmax > 0 else 1)
    cs = ax.contourf(g.r * 1e3, g.z * 1e3, np.clip(gd, 0, levels[-1]), levels=levels, cmap="magma_r")
    cb = fig.colorbar(cs, ax=ax, pad=0.01)
    cb.set_label(r"$\dot\gamma$ [1/s]")
    vp = valid_rows(prof)
    if vp is not None and vp["z"].size:
        z = vp["z"] * 1e3
        ax.plot(vp["R_c"] * 1e3, z, "-", color="c", lw=1.2, label=r"$R_c$")
        ax.plot((vp["R_c"] - vp["W"]) * 1e3, z, "--", color="c", lw=1.0, label=r"$R_c \pm W$")
        ax.plot((vp["R_c"] + vp["W"]) * 1e3, z, "--", color="c", lw=1.0)
        ax.legend(loc="upper left", frameon=False)
    ax.set_xlabel(r"$r$ [mm]")
    ax.set_ylabel(r"$z$ [mm]")
    ax.set_xlim(*g.r_edges_mm())
    ax.set_ylim(0, (H * 1.15 if H else g.z[-1]) * 1e3)
    save(fig, outdir, "gamma_dot")


def fig_band_profiles(res, prof, outdir):
    H = fnum(get(res, "filling_height"))
    Rs = fnum(get(res, "cell", "split_radius"))
    W_top = fnum(get(res, "shear_band", "W"))
    vp = valid_rows(prof)
    if vp is None or vp["z"].size == 0 or not H or not Rs:
        warn("band_profiles needs valid profile rows, filling_height and cell.split_radius: skipped")
        return
    if not W_top:
        W_top = float(np.interp(0.8 * H, vp["z"], vp["W"]))
        warn("results.json has no shear_band.W: W_top interpolated at 0.8 H")
    fig, (a, b) = plt.subplots(1, 2, figsize=(6.3, 2.7), constrained_layout=True)
    a.errorbar(vp["z"] / H, vp["W"] / W_top, yerr=vp["W_err"] / W_top, fmt="o", ms=3, capsize=2, lw=0.8, color="k")
    a.axhline(1, color="0.6", ls=":", lw=0.8)
    a.set_xlabel(r"$z/H$")
    a.set_ylabel(r"$W/W_\mathrm{top}$")
    b.errorbar(vp["z"] / Rs, vp["R_c"] / Rs, yerr=vp["R_c_err"] / Rs, fmt="o", ms=3, capsize=2, lw=0.8, color="k",
               label="this run")
    # Fenistein & van Hecke (2004): surface band centre 1 - R_c/R_s = (H/R_s)^(5/2).
    b.plot([H / Rs], [1 - (H / Rs) ** 2.5], "s", mfc="none", mec="tab:red", ms=6, label="FvH 2004, surface")
    b.set_xlabel(r"$z/R_s$")
    b.set_ylabel(r"$R_c/R_s$")
    b.legend(frameon=False, loc="lower left")
    save(fig, outdir, "band_profiles")


def fig_friction(g, res, outdir):
    P, tau = g.f["P"], g.f["tau"]
    bulk = material_mask(g) & np.isfinite(P) & np.isfinite(tau) & (P > 0)
    sel = bulk & (g.f["friction_selected"] > 0.5) if "friction_selected" in g.f else None
    if sel is None:
        warn("fields.csv has no friction_selected column: friction figure shows all bulk points only")
    fig, ax = plt.subplots(figsize=(4.2, 3.2), constrained_layout=True)
    ax.plot(P[bulk & ~(sel if sel is not None else False)], tau[bulk & ~(sel if sel is not None else False)], ".",
            ms=2, color="0.75", label="other nodes with material", rasterized=True)
    if sel is not None and sel.any():
        sc = ax.scatter(P[sel], tau[sel], c=g.f["gamma_dot"][sel], s=9, cmap="viridis", zorder=3,
                        label=r"$\dot\gamma > 0.8\,\dot\gamma_\mathrm{max}(z)$")
        cb = fig.colorbar(sc, ax=ax, pad=0.01)
        cb.set_label(r"$\dot\gamma$ [1/s]")
    mu, mu_err, n = fnum(get(res, "friction", "mu")), fnum(get(res, "friction", "mu_err")), get(res, "friction", "n_points")
    pmax = np.nanmax(P[bulk]) if bulk.any() else 1
    if mu is not None:
        x = np.array([0, pmax])
        lab = r"$\tau = \mu P$, $\mu$ = %.3f" % mu + (r" $\pm$ %.3f" % mu_err if mu_err is not None else "")
        if n is not None:
            lab += " (%s points)" % n
        ax.plot(x, mu * x, "-", color="tab:red", lw=1.2, label=lab, zorder=4)
    ax.set_xlim(0, pmax * 1.05)
    ax.set_ylim(0, None)
    ax.set_xlabel(r"$P$ [Pa]")
    ax.set_ylabel(r"$\tau$ [Pa]")
    ax.legend(frameon=False, loc="upper left")
    save(fig, outdir, "friction")


def species_means(res, sp):
    seg = get(res, "segregation")
    if isinstance(seg, dict):
        s = seg.get(sp) or get(seg, "species", sp)
        if isinstance(s, dict):
            return fnum(s.get("mean_r")), fnum(s.get("mean_z"))
    if isinstance(seg, list):
        for s in seg:
            if isinstance(s, dict) and s.get("species") == sp:
                return fnum(s.get("mean_r")), fnum(s.get("mean_z"))
    return None, None


def fig_segregation(seg, res, outdir):
    species = [k[2:] for k in seg if k.startswith("p_")]
    fig, axes = plt.subplots(1, 2, figsize=(6.3, 2.6), constrained_layout=True)
    for ax, axis, xlabel in ((axes[0], "r", r"$r$ [mm]"), (axes[1], "z", r"$z$ [mm]")):
        rows = seg["axis"] == axis
        if not rows.any():
            continue
        lo, hi = seg["lo"][rows] * 1e3, seg["hi"][rows] * 1e3
        edges = np.append(lo, hi[-1])
        for k, sp in enumerate(species):
            color = SPECIES_COLOR.get(sp, "C%d" % k)
            ax.stairs(seg["p_" + sp][rows], edges, color=color, lw=1.2, label=SPECIES_LABEL.get(sp, sp))
            m = species_means(res, sp)[0 if axis == "r" else 1]
            if m is not None:
                ax.axvline(m * 1e3, color=color, ls=":", lw=0.9)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(r"$p(%s)$" % axis)
        ax.set_ylim(0, None)
    axes[0].legend(frameon=False, loc="upper left", title="dotted: mean", title_fontsize=7)
    save(fig, outdir, "segregation")


def fig_timeseries(ts, res, outdir):
    lam = ts.get("lambda")
    if lam is None:
        warn("timeseries.csv has no lambda column: timeseries skipped")
        return
    fig, axes = plt.subplots(2, 2, figsize=(6.3, 4.4), sharex=True, constrained_layout=True)
    win = get(res, "analysis", "lambda_window")
    panels = [
        (axes[0, 0], [("kinetic_energy", "k", None)], "kinetic energy [J]", True),
        (axes[0, 1], [("torque_disk", "k", None)], r"torque on disk [N m]", False),
        (axes[1, 0], [("mean_z_A", SPECIES_COLOR["A"], SPECIES_LABEL["A"]), ("mean_z_B", SPECIES_COLOR["B"], SPECIES_LABEL["B"])],
         r"mean $z$ [mm]", False),
        (axes[1, 1], [("mean_r_A", SPECIES_COLOR["A"], SPECIES_LABEL["A"]), ("mean_r_B", SPECIES_COLOR["B"], SPECIES_LABEL["B"])],
         r"mean $r$ [mm]", False),
    ]
    for ax, series, ylabel, logy in panels:
        drawn = False
        for col, color, label in series:
            if col not in ts:
                continue
            y = ts[col] * (1e3 if "mean_" in col else 1)
            ax.plot(lam, y, "-", color=color, lw=0.9, label=label)
            drawn = True
        if not drawn:
            ax.text(0.5, 0.5, "not in timeseries.csv", transform=ax.transAxes, ha="center", color="0.5")
        if logy and drawn and np.all(ts[series[0][0]][np.isfinite(ts[series[0][0]])] > 0):
            ax.set_yscale("log")
        has_win = isinstance(win, list) and len(win) == 2
        if has_win:
            ax.axvspan(win[0], win[1], color="0.9", zorder=0, lw=0)
        ax.set_ylabel(ylabel)
        if series[0][2] and drawn:
            ax.legend(frameon=False, loc="best")
        elif ax is axes[0, 0] and has_win:
            ax.legend(handles=[Patch(color="0.9", label="averaging window")], frameon=False, loc="upper right")
    for ax in axes[1]:
        ax.set_xlabel(r"$\lambda = \omega_o t$ [rad]")
    save(fig, outdir, "timeseries")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir", help="run directory written by 'shearzone run'")
    args = ap.parse_args(argv)
    run = args.run_dir
    if not os.path.isdir(run):
        print("plot_run: %s is not a directory" % run, file=sys.stderr)
        return 2
    outdir = os.path.join(run, "figures")
    os.makedirs(outdir, exist_ok=True)
    style()

    res = load(run, "results.json", "run metadata (figures drawn without it)") or {}
    table = load(run, "fields.csv", "omega_map, omega_profiles, gamma_dot, friction")
    prof = load(run, "profile.csv", "shear-band fits")
    if prof is not None and not all(c in prof and prof[c].dtype.kind in "fi" for c in PROFILE_COLUMNS):
        warn("profile.csv lacks numeric columns %s: shear-band fits skipped" % ", ".join(PROFILE_COLUMNS))
        prof = None
    g = Grid(table) if table is not None else None

    def attempt(name, fn, *a):
        try:
            fn(*a)
        except Exception as e:  # one broken figure must not cost the others
            warn("%s failed: %s: %s" % (name, type(e).__name__, e))
            plt.close("all")

    if g is not None:
        if g.has("omega", "density"):
            attempt("omega_map", fig_omega_map, g, res, outdir)
            attempt("omega_profiles", fig_omega_profiles, g, res, prof, outdir)
        else:
            warn("fields.csv lacks omega/density: omega figures skipped")
        if g.has("gamma_dot", "density"):
            attempt("gamma_dot", fig_gamma_dot, g, res, prof, outdir)
        if g.has("P", "tau", "density", "gamma_dot"):
            attempt("friction", fig_friction, g, res, outdir)
        else:
            warn("fields.csv lacks P/tau: friction skipped")
    if prof is not None:
        attempt("band_profiles", fig_band_profiles, res, prof, outdir)
    seg = load(run, "segregation.csv", "segregation")
    if seg is not None:
        attempt("segregation", fig_segregation, seg, res, outdir)
    ts = load(run, "timeseries.csv", "timeseries")
    if ts is not None:
        attempt("timeseries", fig_timeseries, ts, res, outdir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
