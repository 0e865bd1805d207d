"""Command lines of the package: the figures of a run and of a study.

    /usr/bin/python3 -m shearzone plot RUN_DIR
    /usr/bin/python3 -m shearzone plot-study STUDY_DIR [--case real] [--x 0 0.5 1]

scripts/plot_run.py and scripts/plot_study.py (what `shearzone plot` and
`shearzone study --collect` run) call plot_run_main and plot_study_main.
"""
import argparse
import os
import sys

import matplotlib

RUN_DOC = """Figures of one shearzone run (docs/analysis.md).

    plot_run.py RUN_DIR

Reads RUN_DIR/fields.h5 (or fields.csv), profile.csv, segregation.csv,
timeseries.csv and results.json, writes RUN_DIR/figures/<name>.png and .pdf:

    omega_map       omega/omega_o over (r, z), R_s and H marked
    omega_profiles  omega(r)/omega_o at several heights with the erf fits
    gamma_dot       strain-rate contours with R_c and R_c +- W
    band_profiles   W/W_top vs z/H and R_c/R_s vs z/R_s
    friction        tau vs P, band-centre points and the fit tau = mu P
    segregation     p(r) and p(z) per species
    timeseries      kinetic energy, torque, mean r and z per species vs lambda

A missing input file (or column) skips the figures that need it with a
warning; the others are still made. Each figure is a function of
shearzone.plot (docs/python.md).
"""

STUDY_DOC = """Figures of a shearzone study (docs/study.md, "Studies").

    plot_study.py STUDY_DIR [--case real] [--x 0 0.5 1]

Reads STUDY_DIR/study_results.json (written by 'shearzone study ... --collect')
and, for the profile and map figures, the case directories' results.json,
profile.csv and fields. Writes STUDY_DIR/figures/<name>.png and .pdf:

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


def plot_run_main(argv=None, prog="plot_run"):
    matplotlib.use("Agg")
    from . import plot

    ap = argparse.ArgumentParser(prog=prog, description=RUN_DOC, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir", help="run directory written by 'shearzone run'")
    args = ap.parse_args(argv)
    if not os.path.isdir(args.run_dir):
        print("%s: %s is not a directory" % (prog, args.run_dir), file=sys.stderr)
        return 2
    plot._print_warnings(prog)
    plot.run_figures(args.run_dir, tag=prog)
    return 0


def plot_study_main(argv=None, prog="plot_study"):
    matplotlib.use("Agg")
    from . import plot
    from ._study import Study

    ap = argparse.ArgumentParser(prog=prog, description=STUDY_DOC,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study_dir", help="study directory (holds study_results.json)")
    ap.add_argument("--case", default="real", help="material case of the profile and map figures (default: real)")
    ap.add_argument("--x", type=float, nargs="+", default=[0.0, 0.5, 1.0],
                    help="mixing ratios of the profile and map figures (default: 0 0.5 1)")
    args = ap.parse_args(argv)
    path = os.path.join(args.study_dir, "study_results.json")
    if not os.path.exists(path):
        print("%s: %s not found (run 'shearzone study STUDY.toml --collect' first)" % (prog, path), file=sys.stderr)
        return 2
    try:
        study = Study(args.study_dir)
        study.results  # noqa: B018 (read now: a broken file is exit 2, not a figure's warning)
    except (OSError, ValueError, KeyError) as e:
        print("%s: cannot read %s: %s" % (prog, path, e), file=sys.stderr)
        return 2
    plot._print_warnings(prog)
    plot.study_figures(study, case=args.case, xs=args.x, tag=prog)
    return 0


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    commands = {"plot": plot_run_main, "plot-study": plot_study_main}
    if not argv or argv[0] not in commands:
        print("usage: python3 -m shearzone {plot RUN_DIR | plot-study STUDY_DIR [--case C] [--x X ...]}",
              file=sys.stderr)
        return 2
    return commands[argv[0]](argv[1:], prog="shearzone " + argv[0])
