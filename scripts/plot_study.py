#!/usr/bin/python3
"""Figures of a shearzone study: `shearzone study ... --collect` runs this.

    plot_study.py STUDY_DIR [--case real] [--x 0 0.5 1]

A thin wrapper: the figures are functions of the shearzone package
(python/shearzone/plot.py, docs/python.md); --help lists them.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "python"))
from shearzone.cli import plot_study_main  # noqa: E402

if __name__ == "__main__":
    sys.exit(plot_study_main())
