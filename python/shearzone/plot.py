"""Figures of runs and studies, one function per figure.

Each function draws into the axes it is given (or into a new figure when
ax/axes is None) and returns them, so a notebook can compose its own figures:

    fig, ax = plt.subplots()
    shearzone.plot.omega_map(run, ax=ax)

Run figures (shearzone.Run):  omega_map, omega_profiles, gamma_dot, band_edges,
band_profiles, friction, segregation, timeseries.
Study figures (shearzone.Study): band_vs_X, mu_vs_X, and band_profiles /
omega_maps / band_edges over the study's runs at chosen X.

run_figures(run) and study_figures(study) write the standard sets as PNG and
PDF (what `shearzone plot DIR` and `shearzone study --collect` draw).
A function whose input file is missing raises shearzone.MissingOutput; softer
gaps (a missing key of results.json) give a ShearzoneWarning and a fallback.
"""
import math
import os
import sys
import warnings

import numpy as np
import matplotlib.pyplot as plt
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize
from matplotlib.patches import Patch
from matplotlib.ticker import MaxNLocator

from ._util import fnum, get
from ._run import MissingOutput, Run

SPECIES_LABEL = {"A": "A (soft)", "B": "B (hard)"}
SPECIES_COLOR = {"A": "tab:blue", "B": "tab:red"}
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
RUN_FIGURES = ("omega_map", "omega_profiles", "gamma_dot", "band_profiles", "friction", "segregation", "timeseries")
STUDY_FIGURES = ("W_Rc_real", "W_Rc_cases", "mu", "band_profiles", "omega_maps")

# The figures' style: small print for a two-column paper.
STYLE = {
    "font.size": 9, "axes.labelsize": 9, "axes.titlesize": 9, "legend.fontsize": 8,
    "xtick.labelsize": 8, "ytick.labelsize": 8, "xtick.direction": "in", "ytick.direction": "in",
    "xtick.top": True, "ytick.right": True, "axes.linewidth": 0.8, "lines.linewidth": 1.2,
    "savefig.dpi": 300, "figure.dpi": 100, "pdf.fonttype": 42,
}


class ShearzoneWarning(UserWarning):
    """A figure was drawn with a fallback for missing data."""


def _warn(msg):
    warnings.warn(msg, ShearzoneWarning, stacklevel=3)


def style(**overrides):
    """Applies the figures' style to matplotlib's rcParams (for a notebook)."""
    plt.rcParams.update(dict(STYLE, **overrides))


def _axes(ax, figsize, nrows=1, ncols=1, **kw):
    """`ax` as given, or new axes in a new figure."""
    if ax is not None:
        return ax
    fig, ax = plt.subplots(nrows, ncols, figsize=figsize, constrained_layout=True, **kw)
    return ax


# ---------------------------------------------------------------- run data

def _results(run):
    """results.json, or {} when the run has none (or an unreadable one:
    run_figures says so once)."""
    try:
        return run.results if run.has("results.json") else {}
    except (OSError, ValueError):
        return {}


PROFILE_COLUMNS = ("z", "R_c", "R_c_err", "W", "W_err", "r2", "valid")


def valid_profile(run):
    """The rows of profile.csv whose fit is valid, as {column: array}; None
    when the run has no usable profile.csv (missing, or without the numeric
    columns z, R_c, W, valid)."""
    if not run.has("profile.csv"):
        return None
    try:
        prof = run.profile
    except (OSError, ValueError) as e:
        _warn("cannot read %s (%s): shear-band fits skipped" % (run.file("profile.csv"), e))
        return None
    if not all(c in prof and prof[c].dtype.kind in "fi" for c in ("z", "R_c", "W", "valid")):
        return None
    ok = ((prof["valid"] > 0.5) & np.isfinite(prof["R_c"]) & np.isfinite(prof["W"])).to_numpy()
    return {c: prof[c].to_numpy()[ok] for c in prof.columns if prof[c].dtype.kind in "fi"}


def omega_o(run):
    """The disk's angular velocity [rad/s]: results.json's cell.omega, else
    taken from the fields (the core co-rotates with the disk)."""
    w0 = fnum(get(_results(run), "cell", "omega"))
    if w0:
        return w0
    g = run.fields
    om = g["omega"][g.material_mask()]
    om = om[np.isfinite(om)]
    w0 = float(np.percentile(om, 99)) if om.size else 1.0
    _warn("results.json has no cell.omega: omega_o = %.4g rad/s taken from the rotating core" % w0)
    return w0 if w0 > 0 else 1.0


def _height_and_split(run):
    res = _results(run)
    return fnum(get(res, "filling_height")), fnum(get(res, "cell", "split_radius"))


def _x_label(run):
    x = fnum(get(_results(run), "sample", "X"))
    return (r"$X$ = %g" % x) if x is not None else run.name


def _runs(runs):
    return [runs] if isinstance(runs, Run) else [r for r in runs if r is not None]


def erf_profile(r, rc, w):
    """The shear band's fit ω/ω_o = 1/2 - 1/2 erf((r - R_c)/W)."""
    return 0.5 - 0.5 * np.array([math.erf((x - rc) / w) for x in np.atleast_1d(r)])


# ---------------------------------------------------------------- run figures

def omega_map(run, ax=None, colorbar=True, band=False):
    """ω/ω_o over (r, z) where there is material, R_s and H marked; with
    band=True also the band centre R_c(z) of profile.csv."""
    ax = _axes(ax, (6.3, 2.6))
    g = run.fields
    w0 = omega_o(run)
    H, Rs = _height_and_split(run)
    om = np.where(g.material_mask(), g["omega"] / w0, np.nan)
    pc = ax.pcolormesh(g.r * 1e3, g.z * 1e3, om, shading="nearest", cmap="viridis", vmin=0, vmax=1,
                       rasterized=True)
    if colorbar:
        ax.figure.colorbar(pc, ax=ax, pad=0.01).set_label(r"$\omega/\omega_o$")
    if band:
        vp = valid_profile(run)
        if vp is not None and vp["z"].size:
            ax.plot(vp["R_c"] * 1e3, vp["z"] * 1e3, "-", color="w", lw=1.0, label=r"$R_c(z)$")
    if Rs:
        ax.axvline(Rs * 1e3, color="w", ls="--", lw=0.9)
        ax.annotate(r"$R_s$", (Rs * 1e3, 0), xytext=(3, 3), textcoords="offset points", color="w", va="bottom")
    if H:
        ax.axhline(H * 1e3, color="0.6", ls=":", lw=0.9)
        ax.annotate(r"$H$", (g.r[0] * 1e3, H * 1e3), xytext=(3, 2), textcoords="offset points", color="0.4",
                    va="bottom")
    ax.set_xlabel(r"$r$ [mm]")
    ax.set_ylabel(r"$z$ [mm]")
    ax.set_xlim(*(e * 1e3 for e in g.r_edges()))
    ax.set_ylim(0, (H * 1.15 if H else g.z[-1]) * 1e3)
    return ax


def omega_profiles(run, ax=None):
    """ω(r)/ω_o at up to five heights (points) with the erf fits of profile.csv (lines)."""
    ax = _axes(ax, (4.2, 3.0))
    g = run.fields
    w0 = omega_o(run)
    _, Rs = _height_and_split(run)
    vp = valid_profile(run)
    if vp is None or vp["z"].size == 0:
        _warn("no valid shear-band rows: omega_profiles without fits")
        vp = None
    mask = g.material_mask()
    if vp is not None:
        picks = np.unique(np.linspace(0, vp["z"].size - 1, min(5, vp["z"].size)).round().astype(int))
        heights = vp["z"][picks]
    else:
        zs = g.z[mask.any(axis=1)]
        heights = zs[np.linspace(0, zs.size - 1, min(5, zs.size)).round().astype(int)] if zs.size else []
    cmap = plt.get_cmap("plasma")
    rr = np.linspace(g.r[0], g.r[-1], 400)
    dz = g.z[1] - g.z[0] if g.z.size > 1 else 1
    for k, z in enumerate(heights):
        iz = int(np.argmin(np.abs(g.z - z)))
        c = cmap(0.1 + 0.75 * k / max(1, len(heights) - 1))
        sel = mask[iz]
        ax.plot(g.r[sel] * 1e3, g["omega"][iz, sel] / w0, "o", ms=2.2, color=c,
                label=r"$z$ = %.1f mm" % (g.z[iz] * 1e3))
        if vp is not None:
            j = int(np.argmin(np.abs(vp["z"] - g.z[iz])))
            if abs(vp["z"][j] - g.z[iz]) < 1e-9 + 0.5 * dz:
                ax.plot(rr * 1e3, erf_profile(rr, vp["R_c"][j], vp["W"][j]), "-", color=c, lw=1.0)
    if Rs:
        ax.axvline(Rs * 1e3, color="0.5", ls="--", lw=0.8)
        ax.annotate(r"$R_s$", (Rs * 1e3, 1.02), xytext=(3, 0), textcoords="offset points", color="0.4")
    ax.set_xlabel(r"$r$ [mm]")
    ax.set_ylabel(r"$\omega(r)/\omega_o$")
    ax.set_ylim(-0.05, 1.1)
    ax.legend(loc="lower left", frameon=False, title="points: data, lines: erf fit", title_fontsize=7)
    return ax


def gamma_dot(run, ax=None, colorbar=True):
    """Strain-rate contours γ̇(r, z) with the band's centre R_c and edges R_c ± W
    (paper Fig. 6a)."""
    ax = _axes(ax, (6.3, 2.6))
    g = run.fields
    H, _ = _height_and_split(run)
    gd = np.where(g.material_mask(), g["gamma_dot"], np.nan)
    finite = gd[np.isfinite(gd)]
    vmax = np.percentile(finite, 99.5) if finite.size else 1
    levels = MaxNLocator(nbins=20).tick_values(0, vmax if vmax > 0 else 1)
    cs = ax.contourf(g.r * 1e3, g.z * 1e3, np.clip(gd, 0, levels[-1]), levels=levels, cmap="magma_r")
    if colorbar:
        ax.figure.colorbar(cs, ax=ax, pad=0.01).set_label(r"$\dot\gamma$ [1/s]")
    vp = valid_profile(run)
    if vp is not None and vp["z"].size:
        z = vp["z"] * 1e3
        ax.plot(vp["R_c"] * 1e3, z, "-", color="c", lw=1.2, label=r"$R_c$")
        ax.plot((vp["R_c"] - vp["W"]) * 1e3, z, "--", color="c", lw=1.0, label=r"$R_c \pm W$")
        ax.plot((vp["R_c"] + vp["W"]) * 1e3, z, "--", color="c", lw=1.0)
        ax.legend(loc="upper left", frameon=False)
    ax.set_xlabel(r"$r$ [mm]")
    ax.set_ylabel(r"$z$ [mm]")
    ax.set_xlim(*(e * 1e3 for e in g.r_edges()))
    ax.set_ylim(0, (H * 1.15 if H else g.z[-1]) * 1e3)
    return ax


def band_edges(runs, ax=None, labels=None, colors=None):
    """The band's centre R_c(z) (solid) and edges R_c ± W (dashed) of one run
    or several (e.g. X = 0, 0.5, 1: paper Fig. 6b), valid heights only."""
    runs = _runs(runs)
    ax = _axes(ax, (4.2, 3.0))
    drawn = 0
    for k, run in enumerate(runs):
        vp = valid_profile(run)
        if vp is None or vp["z"].size == 0:
            _warn("band_edges: %s has no valid profile rows: skipped" % run.path)
            continue
        color = colors[k] if colors is not None else X_COLORS[k % len(X_COLORS)]
        z = vp["z"] * 1e3
        ax.plot(vp["R_c"] * 1e3, z, "-", color=color, lw=1.2,
                label=labels[k] if labels is not None else _x_label(run))
        ax.plot((vp["R_c"] - vp["W"]) * 1e3, z, "--", color=color, lw=0.9)
        ax.plot((vp["R_c"] + vp["W"]) * 1e3, z, "--", color=color, lw=0.9)
        drawn += 1
    if not drawn:
        raise ValueError("band_edges: no run with valid profile rows")
    _, Rs = _height_and_split(runs[0])
    if Rs:
        ax.axvline(Rs * 1e3, color="0.5", ls=":", lw=0.8)
    ax.set_xlabel(r"$r$ [mm]")
    ax.set_ylabel(r"$z$ [mm]")
    ax.legend(frameon=False, loc="best", title=r"solid: $R_c$, dashed: $R_c \pm W$", title_fontsize=7)
    return ax


def band_profiles(runs, axes=None, labels=None, colors=None):
    """W/W_top vs z/H and R_c/R_s vs z/R_s (two axes), with Fenistein & van
    Hecke's surface value 1 - R_c/R_s = (H/R_s)^{5/2}: one run (black
    points) or several (e.g. X = 0, 0.5, 1: paper Fig. 6c, d)."""
    runs = _runs(runs)
    a, b = _axes(axes, (6.3, 2.7 if len(runs) == 1 else 2.8), 1, 2)
    single = len(runs) == 1
    drawn = 0
    H_any = Rs_any = None
    for k, run in enumerate(runs):
        vp = valid_profile(run)
        H, Rs = _height_and_split(run)
        if vp is None or vp["z"].size == 0 or not H or not Rs:
            msg = "band_profiles: %s has no valid profile rows, filling_height or cell.split_radius" % run.path
            if single:
                raise ValueError(msg)
            _warn(msg + ": skipped")
            continue
        W_top = fnum(get(_results(run), "shear_band", "W"))
        if not W_top:
            W_top = float(np.interp(0.8 * H, vp["z"], vp["W"]))
            _warn("%s: results.json has no shear_band.W: W_top interpolated at 0.8 H" % run.path)
        We = vp.get("W_err", np.zeros_like(vp["W"]))
        Re = vp.get("R_c_err", np.zeros_like(vp["R_c"]))
        if single:
            kw = dict(fmt="o", ms=3, capsize=2, lw=0.8, color="k")
            lab = "this run"
        else:
            color = colors[k] if colors is not None else X_COLORS[k % len(X_COLORS)]
            kw = dict(fmt="osD^v"[k % 5] + "-", ms=2.5, lw=0.8, capsize=1.5, color=color)
            lab = labels[k] if labels is not None else _x_label(run)
        a.errorbar(vp["z"] / H, vp["W"] / W_top, yerr=We / W_top, label=None if single else lab, **kw)
        b.errorbar(vp["z"] / Rs, vp["R_c"] / Rs, yerr=Re / Rs, label=lab, **kw)
        H_any, Rs_any = H, Rs
        drawn += 1
    if not drawn:
        raise ValueError("band_profiles: nothing to draw")
    a.axhline(1, color="0.6", ls=":", lw=0.8)
    a.set_xlabel(r"$z/H$")
    a.set_ylabel(r"$W/W_\mathrm{top}$")
    if not single:
        case = get(_results(runs[0]), "sample", "case")
        a.legend(frameon=False, loc="best", title=(CASE_LABEL.get(case, case) + " case") if case else None,
                 title_fontsize=7.5)
    # Fenistein & van Hecke (2004): surface band centre 1 - R_c/R_s = (H/R_s)^(5/2),
    # for shallow layers (H/R_s up to ~0.6; one run's figure marks it regardless).
    if single or H_any / Rs_any <= 0.6:
        b.plot([H_any / Rs_any], [1 - (H_any / Rs_any) ** 2.5], "s", mfc="none",
               mec="tab:red" if single else "0.3", ms=6, label="FvH 2004, surface")
    b.set_xlabel(r"$z/R_s$")
    b.set_ylabel(r"$R_c/R_s$")
    b.legend(frameon=False, loc="lower left" if single else "best")
    return a, b


def friction(run, ax=None):
    """τ vs P at the nodes with material; the band-centre nodes the fit used,
    coloured by γ̇, and the fit τ = μ P of results.json (paper Fig. 8a)."""
    ax = _axes(ax, (4.2, 3.2))
    g = run.fields
    res = _results(run)
    P, tau = g["P"], g["tau"]
    bulk = g.material_mask() & np.isfinite(P) & np.isfinite(tau) & (P > 0)
    sel = bulk & (g["friction_selected"] > 0.5) if "friction_selected" in g else None
    if sel is None:
        _warn("fields have no friction_selected: friction figure shows all bulk points only")
    other = bulk & ~sel if sel is not None else bulk
    ax.plot(P[other], tau[other], ".", ms=2, color="0.75", label="other nodes with material", rasterized=True)
    if sel is not None and sel.any():
        sc = ax.scatter(P[sel], tau[sel], c=g["gamma_dot"][sel], s=9, cmap="viridis", zorder=3,
                        label=r"$\dot\gamma > 0.8\,\dot\gamma_\mathrm{max}(z)$")
        ax.figure.colorbar(sc, ax=ax, pad=0.01).set_label(r"$\dot\gamma$ [1/s]")
    mu, mu_err = fnum(get(res, "friction", "mu")), fnum(get(res, "friction", "mu_err"))
    n = get(res, "friction", "n_points")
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
    return ax


def species_means(run, sp):
    """(mean r, mean z) [m] of species `sp` from results.json's segregation."""
    s = get(_results(run), "segregation", sp)
    if isinstance(s, dict):
        return fnum(s.get("mean_r")), fnum(s.get("mean_z"))
    return None, None


def segregation(run, axes=None):
    """p(r) and p(z) per species (two axes), means dotted (paper Fig. 3)."""
    a, b = _axes(axes, (6.3, 2.6), 1, 2)
    seg = run.segregation
    species = [c[2:] for c in seg.columns if c.startswith("p_")]
    for ax, axis, xlabel in ((a, "r", r"$r$ [mm]"), (b, "z", r"$z$ [mm]")):
        rows = (seg["axis"] == axis).to_numpy()
        if not rows.any():
            continue
        lo, hi = seg["lo"].to_numpy()[rows] * 1e3, seg["hi"].to_numpy()[rows] * 1e3
        edges = np.append(lo, hi[-1])
        for k, sp in enumerate(species):
            color = SPECIES_COLOR.get(sp, "C%d" % k)
            ax.stairs(seg["p_" + sp].to_numpy()[rows], edges, color=color, lw=1.2, label=SPECIES_LABEL.get(sp, sp))
            m = species_means(run, sp)[0 if axis == "r" else 1]
            if m is not None:
                ax.axvline(m * 1e3, color=color, ls=":", lw=0.9)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(r"$p(%s)$" % axis)
        ax.set_ylim(0, None)
    a.legend(frameon=False, loc="upper left", title="dotted: mean", title_fontsize=7)
    return a, b


def timeseries(run, axes=None):
    """Kinetic energy, torque on the disk, mean z and mean r per species vs λ
    (2 x 2 axes), the analysis window shaded (paper Fig. 4 in the lower row)."""
    ts = run.timeseries
    if "lambda" not in ts:
        raise ValueError("timeseries.csv has no lambda column")
    axes = _axes(axes, (6.3, 4.4), 2, 2, sharex=True)
    lam = ts["lambda"].to_numpy()
    win = get(_results(run), "analysis", "lambda_window")
    panels = [
        (axes[0, 0], [("kinetic_energy", "k", None)], "kinetic energy [J]", True),
        (axes[0, 1], [("torque_disk", "k", None)], r"torque on disk [N m]", False),
        (axes[1, 0], [("mean_z_A", SPECIES_COLOR["A"], SPECIES_LABEL["A"]),
                      ("mean_z_B", SPECIES_COLOR["B"], SPECIES_LABEL["B"])], r"mean $z$ [mm]", False),
        (axes[1, 1], [("mean_r_A", SPECIES_COLOR["A"], SPECIES_LABEL["A"]),
                      ("mean_r_B", SPECIES_COLOR["B"], SPECIES_LABEL["B"])], r"mean $r$ [mm]", False),
    ]
    has_win = isinstance(win, list) and len(win) == 2
    for ax, series, ylabel, logy in panels:
        drawn = False
        for col, color, label in series:
            if col not in ts:
                continue
            y = ts[col].to_numpy() * (1e3 if "mean_" in col else 1)
            ax.plot(lam, y, "-", color=color, lw=0.9, label=label)
            drawn = True
        if not drawn:
            ax.text(0.5, 0.5, "not in timeseries.csv", transform=ax.transAxes, ha="center", color="0.5")
        if logy and drawn:
            y0 = ts[series[0][0]].to_numpy()
            if np.all(y0[np.isfinite(y0)] > 0):
                ax.set_yscale("log")
        if has_win:
            ax.axvspan(win[0], win[1], color="0.9", zorder=0, lw=0)
        ax.set_ylabel(ylabel)
        if series[0][2] and drawn:
            ax.legend(frameon=False, loc="best")
        elif ax is axes[0, 0] and has_win:
            ax.legend(handles=[Patch(color="0.9", label="averaging window")], frameon=False, loc="upper right")
    for ax in axes[1]:
        ax.set_xlabel(r"$\lambda = \omega_o t$ [rad]")
    return axes


# ---------------------------------------------------------------- study figures

def _sweep0(study):
    """The first value of every sweep axis: the figures draw only those cases."""
    rows = study.rows
    return rows[0].get("sweep", {}) if rows else {}


def _sweep_rows(study):
    s0 = _sweep0(study)
    return [r for r in study.rows if r.get("sweep", {}) == s0]


def _z_top_text(rows):
    zs = [fnum(get(r, "shear_band", "z_top")) for r in rows if r.get("status") == "finished"]
    zs = [z for z in zs if z is not None]
    return (r" at $z_\mathrm{top}$ = %.1f mm" % (np.median(zs) * 1e3)) if zs else r" at $z_\mathrm{top}$"


def _errorbar(ax, x, y, e, color, marker, label, scale=1.0, ls="-"):
    yerr = np.where(np.isfinite(e), e, 0) * scale
    ax.errorbar(x, y * scale, yerr=yerr, fmt=marker, ls=ls, ms=4, lw=0.9, capsize=2, color=color, mfc=color,
                label=label)


def band_vs_X(study, cases=None, axes=None):
    """W(X) and R_c(X) at z_top (two axes) for the given material cases
    (default: every case with a finished run), seeds averaged (paper Fig. 6e, f
    for ["real"], Fig. 7 for the others)."""
    rows = _sweep_rows(study)
    cases = list(cases) if cases is not None else study.cases()
    a, b = _axes(axes, (6.3, 2.7), 1, 2)
    drawn = 0
    for case in cases:
        color, marker = CASE_STYLE.get(case, ("0.3", "x"))
        xw, w, we = study.series(case, "shear_band", "W", rows=rows)
        xr, rc, rce = study.series(case, "shear_band", "R_c", rows=rows)
        if xw.size:
            _errorbar(a, xw, w, we, color, marker, CASE_LABEL.get(case, case), 1e3)
            drawn += 1
        if xr.size:
            _errorbar(b, xr, rc, rce, color, marker, CASE_LABEL.get(case, case), 1e3)
    if not drawn:
        raise ValueError("band_vs_X: no finished case with shear_band.W")
    a.set_xlabel(r"$X$")
    a.set_ylabel(r"$W$ [mm]")
    b.set_xlabel(r"$X$")
    b.set_ylabel(r"$R_c$ [mm]")
    for ax in (a, b):
        ax.set_xlim(-0.05, 1.05)
    fig = a.figure
    if len(cases) > 1:
        fig.suptitle("shear band" + _z_top_text(rows), fontsize=9)
        handles, labels = a.get_legend_handles_labels()
        fig.legend(handles, labels, frameon=False, loc="upper center", bbox_to_anchor=(0.5, 0.0),
                   ncol=min(5, len(labels)))
    elif axes is None:
        fig.suptitle(CASE_LABEL.get(cases[0], cases[0]) + " case: shear band" + _z_top_text(rows), fontsize=9)
    return a, b


def mu_vs_X(study, ax=None):
    """μ(X) for every case with the study's fits (SPEC §7), coefficients ±
    errors in the legend, and the paper's 0.14 + 0.18 X² (paper Fig. 8b)."""
    rows = _sweep_rows(study)
    s0 = _sweep0(study)
    fits = [f for f in study.results.get("fits", []) if f.get("sweep", {}) == s0]
    ax = _axes(ax, (6.3, 3.2))
    xx = np.linspace(0, 1, 101)
    drawn = 0
    for case in study.cases():
        color, marker = CASE_STYLE.get(case, ("0.3", "x"))
        x, mu, e = study.series(case, "friction", "mu", rows=rows)
        if not x.size:
            continue
        label = CASE_LABEL.get(case, case)
        fit = next((f for f in fits if f.get("case") == case and f.get("ok")), None)
        if fit:
            mu0, a = fnum(fit.get("mu_0")), fnum(fit.get("a"))
            mu0e, ae = fnum(fit.get("mu_0_err")), fnum(fit.get("a_err"))
            if mu0 is not None and a is not None:
                quad = "X^2" in fit.get("model", "")
                ax.plot(xx, mu0 + a * (xx ** 2 if quad else xx), "-", color=color, lw=1.0)

                def pm(v, err):
                    return ("%.3f" % v) + (r"$\pm$%.3f" % err if err is not None else "")

                label += r": $\mu$ = %s + (%s) $X%s$" % (pm(mu0, mu0e), pm(a, ae), "^2" if quad else "")
        _errorbar(ax, x, mu, e, color, marker, label, ls="none")
        drawn += 1
    if not drawn:
        raise ValueError("mu_vs_X: no finished case with friction.mu")
    # SPEC §8 / paper: mu = 0.14 + 0.18 X^2 for the real case.
    ax.plot(xx, 0.14 + 0.18 * xx ** 2, "--", color="0.6", lw=1.0, label=r"paper, real: $\mu$ = 0.14 + 0.18 $X^2$")
    ax.set_xlabel(r"$X$")
    ax.set_ylabel(r"macroscopic friction $\mu$")
    ax.set_xlim(-0.05, 1.05)
    ax.legend(frameon=False, loc="upper left", bbox_to_anchor=(1.01, 1.0), title="points: data, lines: fits",
              title_fontsize=7.5)
    return ax


def study_runs(study, case="real", xs=(0.0, 0.5, 1.0)):
    """The first finished run of `case` at each X (first sweep values), the
    ones that are there; for band_profiles, omega_maps and band_edges."""
    return [run for _, run in _study_runs(study, case, xs)]


def _study_runs(study, case, xs):
    """(position in xs, Run) of the runs study_runs finds."""
    s0 = _sweep0(study)
    out = []
    for k, x in enumerate(xs):
        run = study.run_at(case, x, sweep=s0)
        if run is None:
            _warn("no finished %s case at X = %g: skipped" % (case, x))
        else:
            out.append((k, run))
    return out


def omega_maps(runs, axes=None, titles=None):
    """ω/ω_o maps of several runs side by side (e.g. X = 0, 0.5, 1: paper
    Fig. 5a), each with R_c(z) and R_s, one colour bar."""
    runs = _runs(runs)
    for r in [r for r in runs if not (r.has("fields.h5") or r.has("fields.csv"))]:
        _warn("omega_maps: %s has no fields.h5 or fields.csv: skipped" % r.path)
        runs.remove(r)
    if not runs:
        raise ValueError("omega_maps: no run with fields")
    n = len(runs)
    if axes is None:
        fig, axes = plt.subplots(1, n, figsize=(2.5 * n + 0.8, 2.3), sharey=True, constrained_layout=True,
                                 squeeze=False)
        axes = axes[0]
    zmax = 0
    for k, (ax, run) in enumerate(zip(axes, runs)):
        omega_map(run, ax=ax, colorbar=False, band=True)
        zmax = max(zmax, ax.get_ylim()[1])
        ax.set_title(titles[k] if titles is not None else _x_label(run))
        if k:
            ax.set_ylabel("")
    axes[0].set_ylim(0, zmax)
    fig = axes[0].figure
    fig.colorbar(ScalarMappable(Normalize(0, 1), "viridis"), ax=list(axes), pad=0.01, shrink=0.95).set_label(
        r"$\omega/\omega_o$")
    case = get(_results(runs[0]), "sample", "case")
    if case:
        fig.suptitle(CASE_LABEL.get(case, case) + r" case; white: $R_c(z)$, dashed: $R_s$", fontsize=8)
    return axes


# ---------------------------------------------------------------- figure files

def save(fig, outdir, name, tag="shearzone"):
    """fig as outdir/name.png and .pdf; closes it."""
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(outdir, name + "." + ext), bbox_inches="tight")
    plt.close(fig)
    print("%s: wrote figures/%s.png, .pdf" % (tag, name))


def _figure_of(drawn):
    first = drawn
    while isinstance(first, (tuple, list, np.ndarray)):
        first = first[0] if not isinstance(first, np.ndarray) else first.flat[0]
    return first.figure


def _make(outdir, tag, name, fn, *args, **kw):
    """Draws one figure file; a failure costs only that figure (a warning)."""
    try:
        save(_figure_of(fn(*args, **kw)), outdir, name, tag)
        return True
    except Exception as e:  # one broken figure must not cost the others
        _warn("%s failed: %s: %s" % (name, type(e).__name__, e))
        plt.close("all")
        return False


def run_figures(run, outdir=None, tag="plot_run"):
    """The run's standard figures (docs/analysis.md, "Figures") as PNG and PDF
    in outdir (default RUN/figures): omega_map, omega_profiles, gamma_dot,
    band_profiles, friction, segregation, timeseries. Inputs that are missing
    skip the figures needing them, with a warning. Returns the names written."""
    run = run if isinstance(run, Run) else Run(run)
    outdir = outdir or run.file("figures")
    os.makedirs(outdir, exist_ok=True)
    done = []
    with plt.rc_context(STYLE):
        if not run.has("results.json"):
            _warn("results.json not found: figures drawn without the run's metadata")
        else:
            try:
                run.results
            except (OSError, ValueError) as e:
                _warn("cannot read results.json (%s): figures drawn without the run's metadata" % e)
        g = None
        if run.has("fields.h5") or run.has("fields.csv"):
            try:
                g = run.fields
            except (OSError, ValueError, KeyError) as e:
                _warn("cannot read the fields (%s): skipping omega_map, omega_profiles, gamma_dot, friction" % e)
        else:
            _warn("fields.h5 / fields.csv not found: skipping omega_map, omega_profiles, gamma_dot, friction")
        if run.has("profile.csv") and valid_profile(run) is None:
            _warn("profile.csv lacks numeric columns %s: shear-band fits skipped" % ", ".join(PROFILE_COLUMNS))
        elif not run.has("profile.csv"):
            _warn("profile.csv not found: skipping shear-band fits")

        def make(name, fn, *a):
            if _make(outdir, tag, name, fn, *a):
                done.append(name)

        if g is not None:
            if g.has("omega", "density"):
                make("omega_map", omega_map, run)
                make("omega_profiles", omega_profiles, run)
            else:
                _warn("fields lack omega/density: omega figures skipped")
            if g.has("gamma_dot", "density"):
                make("gamma_dot", gamma_dot, run)
            if g.has("P", "tau", "density", "gamma_dot"):
                make("friction", friction, run)
            else:
                _warn("fields lack P/tau: friction skipped")
        if valid_profile(run) is not None:
            make("band_profiles", band_profiles, run)
        for name, fn, f in (("segregation", segregation, "segregation.csv"),
                            ("timeseries", timeseries, "timeseries.csv")):
            if run.has(f):
                make(name, fn, run)
            else:
                _warn("%s not found: skipping %s" % (f, name))
    return done


def study_figures(study, outdir=None, case="real", xs=(0.0, 0.5, 1.0), tag="plot_study"):
    """The study's standard figures (docs/study.md, "Figures") as PNG and PDF
    in outdir (default STUDY/figures): W_Rc_real, W_Rc_cases, mu,
    band_profiles and omega_maps (those two for `case` at the mixing ratios
    xs). Returns the names written."""
    from ._study import Study

    study = study if isinstance(study, Study) else Study(study)
    outdir = outdir or os.path.join(study.path, "figures")
    os.makedirs(outdir, exist_ok=True)
    rows = study.rows
    s0 = _sweep0(study)
    if len(_sweep_rows(study)) < len(rows):
        _warn("the study has sweeps: figures show only %s" %
              ", ".join("%s = %s" % (k, " ".join(v) if isinstance(v, list) else v) for k, v in s0.items()))
    n_missing = sum(1 for r in _sweep_rows(study) if r.get("status") != "finished")
    if n_missing:
        _warn("%d of %d cases are not finished: they are left out" % (n_missing, len(_sweep_rows(study))))
    done = []
    if not study.cases():
        _warn("no finished case: no figures")
        return done
    with plt.rc_context(dict(STYLE, **{"legend.fontsize": 7.5})):
        def make(name, fn, *a, **kw):
            if _make(outdir, tag, name, fn, *a, **kw):
                done.append(name)

        if "real" in study.cases():
            make("W_Rc_real", band_vs_X, study, ["real"])
        else:
            _warn("W_Rc_real: no finished real case: skipped")
        make("W_Rc_cases", band_vs_X, study)
        make("mu", mu_vs_X, study)
        found = _study_runs(study, case, xs)
        runs = [run for _, run in found]
        if runs:
            # Colours follow the position in xs, so X = 1 keeps its colour when X = 0.5 is missing.
            make("band_profiles", band_profiles, runs, colors=[X_COLORS[k % len(X_COLORS)] for k, _ in found])
            make("omega_maps", omega_maps, runs)
        else:
            _warn("band_profiles, omega_maps: no finished %s case at X = %s: skipped"
                  % (case, ", ".join("%g" % x for x in xs)))
    return done


def _print_warnings(tag):
    """Shows ShearzoneWarnings as 'tag: warning: ...' lines on stderr (the scripts' form)."""
    def show(message, category, filename, lineno, file=None, line=None):
        print("%s: warning: %s" % (tag, message), file=sys.stderr)

    warnings.showwarning = show
    warnings.simplefilter("always", ShearzoneWarning)
