"""shearzone from Python: read runs and studies, draw their figures, drive the engine.

    import shearzone as sz
    run = sz.Run("runs/demo")            # config, results, timeseries, profile, fields, snapshots, ...
    study = sz.Study("studies/study-laptop")
    sz.plot.omega_map(run)               # figures as functions (matplotlib)
    run = sz.run("configs/quick.toml", out="runs/x", overrides={"sample.X": 0.5})   # needs the built module
    cell = sz.Cell("tests/cli/tiny.toml")                                          # step a cell by hand

docs/python.md has the details and a worked example.
"""
import importlib

from ._run import Fields, MissingOutput, Run, Sample, Snapshot, Snapshots
from ._study import Study
from .engine import Cell, RunFailed, RunInterrupted, binary, build_dir, contact, core, resume, run

__all__ = ["Run", "Study", "Fields", "Snapshot", "Snapshots", "Sample", "MissingOutput",
           "plot", "run", "resume", "contact", "Cell", "RunFailed", "RunInterrupted", "core", "build_dir", "binary"]


def __getattr__(name):
    # matplotlib (shearzone.plot) loads only when first used: reading runs does
    # not need it. (importlib, not "from . import plot", which would ask this
    # __getattr__ again.)
    if name == "plot":
        return importlib.import_module(__name__ + ".plot")
    raise AttributeError("module 'shearzone' has no attribute %r" % name)
