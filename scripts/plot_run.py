#!/usr/bin/python3
"""Figures of one shearzone run: `shearzone plot DIR` runs this.

    plot_run.py RUN_DIR

A thin wrapper: the figures are functions of the shearzone package
(python/shearzone/plot.py, docs/python.md); --help lists them.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "python"))
from shearzone.cli import plot_run_main  # noqa: E402

if __name__ == "__main__":
    sys.exit(plot_run_main())
