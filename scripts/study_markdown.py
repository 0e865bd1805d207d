"""Markdown tables of a collected study (study_results.csv, study_fits.csv,
study_timing.csv), for docs/RESULTS.md:

    /usr/bin/python3 scripts/study_markdown.py studies/laptop

One table per material case: X, N, W and R_c at z_top (mm, +- standard
error), their change against X = 0 (%), mu +- error; then the fits and the
wall time. Standard library only.
"""
import csv
import math
import sys
from pathlib import Path


def num(s):
    try:
        v = float(s)
    except (TypeError, ValueError):
        return math.nan
    return v


def fmt(v, err=None, scale=1.0, digits=2):
    if math.isnan(v):
        return "–"
    s = f"{v * scale:.{digits}f}"
    if err is not None and not math.isnan(err):
        s += f" ± {err * scale:.{digits}f}"
    return s


def main(study_dir):
    d = Path(study_dir)
    rows = list(csv.DictReader(open(d / "study_results.csv")))
    cases = []
    for r in rows:
        if r["case"] not in cases:
            cases.append(r["case"])
    out = []
    for c in cases:
        rs = sorted((r for r in rows if r["case"] == c), key=lambda r: num(r["X"]))
        base = next((r for r in rs if num(r["X"]) == 0 and r["status"] == "finished"), None)
        out.append(f"#### `{c}`\n")
        out.append("| X | N_A + N_B | H [mm] | z_top [mm] | W [mm] | W vs X=0 | R_c [mm] | R_c vs X=0 | R² | μ | status |")
        out.append("|---|---|---|---|---|---|---|---|---|---|---|")
        for r in rs:
            W, We, Rc, Rce = num(r["W[m]"]), num(r["W_err[m]"]), num(r["R_c[m]"]), num(r["R_c_err[m]"])
            dW = dR = "–"
            if base is not None and not math.isnan(W):
                W0, R0 = num(base["W[m]"]), num(base["R_c[m]"])
                dW = f"{100 * (W / W0 - 1):+.1f} %"
                dR = f"{100 * (Rc / R0 - 1):+.1f} %"
            out.append(
                f"| {r['X']} | {int(num(r['N_A']))} + {int(num(r['N_B']))} | {fmt(num(r['H[m]']), None, 1e3, 2)} | "
                f"{fmt(num(r['z_top[m]']), None, 1e3, 1)} | {fmt(W, We, 1e3)} | {dW} | {fmt(Rc, Rce, 1e3)} | {dR} | "
                f"{fmt(num(r['r2']), None, 1, 4)} | {fmt(num(r['mu']), num(r['mu_err']), 1, 3)} | {r['status']} |")
        out.append("")
    fits = d / "study_fits.csv"
    if fits.exists():
        out.append("#### Fits of μ(X)\n")
        out.append("| case | model | μ_0 | a | χ²/dof | points | note |")
        out.append("|---|---|---|---|---|---|---|")
        for f in csv.DictReader(open(fits)):
            dof = num(f["dof"])
            chi = num(f["chi2"]) / dof if dof > 0 else math.nan
            out.append(f"| {f['case']} | {f['model']} | {fmt(num(f['mu_0']), num(f['mu_0_err']), 1, 3)} | "
                       f"{fmt(num(f['a']), num(f['a_err']), 1, 3)} | {fmt(chi, None, 1, 2)} | {f['n_points']} | {f['note']} |")
        out.append("")
    timing = d / "study_timing.csv"
    if timing.exists():
        t = list(csv.DictReader(open(timing)))
        key = next((k for k in t[0] if "wall" in k), None) if t else None
        if key:
            total = sum(num(r[key]) for r in t if not math.isnan(num(r[key])))
            out.append(f"Sum of the cases' wall times: {total / 3600:.2f} h over {len(t)} cases.\n")
    print("\n".join(out))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "studies/laptop")
