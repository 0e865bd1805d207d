"""Driving the engine from Python: runs, the contact calibrator and a shear
cell to step by hand. Needs the extension module shearzone._core, which
`make build` builds into build/python/shearzone/ (docs/python.md)."""
import glob
import importlib
import json
import os
import sys

import numpy as np

from ._run import Run

_REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


class RunFailed(RuntimeError):
    """A run ended with exit code 1 (e.g. a numerical-health stop): .code, .path."""

    def __init__(self, msg, code, path):
        super().__init__(msg)
        self.code = code
        self.path = path


class RunInterrupted(RunFailed):
    """A run stopped by SIGINT/SIGTERM (exit code 130) after writing a checkpoint:
    shearzone.resume(path) continues it."""


def build_dir():
    """The CMake build directory the package uses: $SHEARZONE_BUILD, else the
    repository's build/ (where `make build` puts it)."""
    return os.environ.get("SHEARZONE_BUILD") or os.path.join(_REPO, "build")


def binary():
    """The `shearzone` executable of that build."""
    return os.environ.get("SHEARZONE_BINARY") or os.path.join(build_dir(), "shearzone")


_core_module = None


def core():
    """The extension module shearzone._core: installed beside this package,
    else found in build_dir()/python/shearzone."""
    global _core_module
    if _core_module is not None:
        return _core_module
    # The CLI's short barrier spin (src/io/runtime_env.hpp says why: libgomp's
    # long default collapses on shared cores). libgomp reads it as it loads,
    # so it counts only if nothing loaded libgomp before; a user's value stays.
    os.environ.setdefault("GOMP_SPINCOUNT", "3000")
    pkg = sys.modules[__package__]
    try:
        _core_module = importlib.import_module(__package__ + "._core")
        return _core_module
    except ImportError:
        pass
    where = os.path.join(build_dir(), "python", "shearzone")
    if not glob.glob(os.path.join(where, "_core*.so")):
        raise ImportError("shearzone._core is not built: run 'make build' (needs Debian's pybind11-dev), or set "
                          "SHEARZONE_BUILD to a build directory holding python/shearzone/_core*.so (looked in %s)"
                          % where)
    # The package's pure-Python half is here and the built half there: one package, two folders.
    if where not in pkg.__path__:
        pkg.__path__.append(where)
    _core_module = importlib.import_module(__package__ + "._core")
    return _core_module


def _override_list(overrides):
    """["section.key=value", ...] from such a list or a {"section.key": value} dict."""
    if overrides is None:
        return []
    if isinstance(overrides, str):
        return [overrides]
    if isinstance(overrides, dict):
        out = []
        for k, v in overrides.items():
            if isinstance(v, bool):
                v = "true" if v else "false"
            out.append("%s=%s" % (k, v))
        return out
    return [str(o) for o in overrides]


def _check(code, path):
    if code == 0:
        return Run(path)
    if code == 130:
        raise RunInterrupted("run %s interrupted; a checkpoint was written: shearzone.resume(%r) continues it"
                             % (path, path), code, path)
    raise RunFailed("run %s failed (exit code %d); see %s" % (path, code, os.path.join(path, "log.txt")),
                    code, path)


def run(config=None, out="runs/quick", overrides=None, threads=0, force=False, quiet=True):
    """`shearzone run CONFIG --out OUT --set ...` in this process; returns the Run.

    config: a TOML file (None: the quick preset); overrides: ["run.lambda_end=6", ...]
    or {"run.lambda_end": 6, "analysis.width": "2 mm"}; threads: OpenMP threads
    (0: run.threads, else all cores); force: replace an existing run directory's
    outputs. Bad input raises ValueError (nothing is written), a failed run
    RunFailed, an interrupted one RunInterrupted. The trajectory is the CLI's
    bit for bit (same final_state_digest)."""
    code = core().run(os.fspath(config) if config else "", _override_list(overrides), os.fspath(out),
                      int(threads), bool(force), bool(quiet))
    return _check(code, os.fspath(out))


def resume(path, overrides=None, threads=0, quiet=True):
    """`shearzone resume PATH --set ...` (only run.lambda_end, run.threads and
    checkpoint.* may change); returns the Run."""
    code = core().resume(os.fspath(path), _override_list(overrides), int(threads), bool(quiet))
    return _check(code, os.fspath(path))


def contact(species=("B", "B"), speed=0.0248, target_e=None, config=None, overrides=None):
    """The contact calibrator, `shearzone contact --species A,B --speed V
    [--target-e E] --json`: a head-on collision of two species through the
    engine's contact law beside the theory (docs/contact.md). With target_e,
    A_n is solved for that restitution at that speed. Returns the CLI's JSON
    as a dict: A_n [s], e, contact_time [s], max_overlap [m], theory {...}."""
    pair = species if isinstance(species, str) else ",".join(species)
    text = core().contact_json(os.fspath(config) if config else "", _override_list(overrides), pair, float(speed),
                               -1.0 if target_e is None else float(target_e))
    return json.loads(text)


class Cell:
    """A shear cell from a config, prepared as `shearzone run` prepares it
    (inserted, settled, floor layer glued, damping off, the disk turning at
    cell.omega), to step by hand: a custom shear protocol in Python.

        cell = shearzone.Cell("configs/quick.toml", overrides={"sample.X": 0.5})
        for omega in (0.52, 0.0, -0.52):
            cell.set_disk_omega(omega)
            cell.step(cell.steps_for_lambda(0.5))
        print(cell.stats()["disk_torque"], cell.x[:, 2].mean())

    Particle arrays (x, v, w, f, t: (N, 3); radius, mass, id, species,
    motion: (N,)) are read-only numpy views of the engine's own arrays, SI
    units: no copy, and a view sees every later step, until the engine
    re-sorts its particles (it does every so many neighbour-list rebuilds)
    and the arrays move. Then layout_version grows, and the old views must
    not be used (their memory is the engine's to free): read cell.x again
    after stepping, or keep copies (cell.particles() gives them in id order).
    """

    ARRAYS = ("id", "species", "motion", "radius", "mass", "x", "v", "w", "f", "t")

    def __init__(self, config=None, overrides=None, threads=0):
        self._c = core().Cell(os.fspath(config) if config else "", _override_list(overrides), int(threads))
        self._views = {}
        self._views_version = self._c.layout_version

    def __repr__(self):
        return "shearzone.Cell(%d particles, t = %.6g s, disk angle %.4g rad)" % (self.size, self.time,
                                                                                self.disk_angle)

    def step(self, n=1):
        """n engine steps (velocity Verlet, dt each)."""
        self._c.run(int(n))

    def steps_for_lambda(self, lam):
        """Steps for the disk to turn by lam [rad] at the config's cell.omega."""
        return self._c.steps_for_lambda(float(lam))

    def set_disk_omega(self, omega):
        """The disk's angular velocity [rad/s] from now on (inner floor, glued
        turning layer and, in a wedge, the inner cylinder)."""
        self._c.set_disk_omega(float(omega))

    def digest(self):
        """The hash of the state that results.json calls final_state_digest."""
        return self._c.digest()

    def stats(self):
        """kinetic_energy [J], contacts, max_overlap_over_d, disk_torque [N m], free_particles."""
        return self._c.stats()

    def array(self, name):
        """The engine's particle array `name` as a read-only view (see the class doc)."""
        if self._views_version != self._c.layout_version:
            self._views = {}
            self._views_version = self._c.layout_version
        if name not in self._views:
            self._views[name] = self._c.array(name)
        return self._views[name]

    def particles(self):
        """Copies of every particle array, sorted by particle id (stable across re-sorting)."""
        order = np.argsort(self.array("id"), kind="stable")
        return {n: self.array(n)[order].copy() for n in Cell.ARRAYS}

    def __getattr__(self, name):
        if name in Cell.ARRAYS:
            return self.array(name)
        if name in _CELL_PROPERTIES:
            return getattr(self._c, name)
        raise AttributeError(name)

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(Cell.ARRAYS) | set(_CELL_PROPERTIES))


# Read-only values of the cell, from the C++ side: time [s], steps (engine
# steps including the preparation), shear_steps_done, dt [s], disk_omega
# [rad/s], disk_angle [rad] (since the start of shearing), config_omega,
# shear_steps (to the config's run.lambda_end), filling_height [m],
# glued_rotating, glued_still, settle_time [s], split_radius, outer_radius
# [m], threads, size (particles), layout_version.
_CELL_PROPERTIES = ("time", "steps", "shear_steps_done", "dt", "disk_omega", "disk_angle", "config_omega",
                    "shear_steps", "filling_height", "glued_rotating", "glued_still", "settle_time",
                    "split_radius", "outer_radius", "threads", "size", "layout_version")
