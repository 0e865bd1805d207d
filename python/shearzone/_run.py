"""shearzone.Run: the files of one run directory (docs/running.md, "The run
directory"; docs/analysis.md, "Outputs"), each read when first asked for.

Units are SI throughout (m, s, kg, Pa, rad/s), as in the files; every table
keeps its header's units in df.attrs["units"], the fields in Fields.units.
"""
import functools
import json
import os
import tomllib
import xml.etree.ElementTree as ET

import h5py
import numpy as np

from . import _vtu
from ._tables import read_table


class MissingOutput(FileNotFoundError):
    """A run (or study) does not hold the file asked for."""


class _Table:
    """A run's CSV table as a DataFrame, read on first access. An output
    added to the run directory is one line in Run: name = _Table("file.csv")."""

    def __init__(self, filename, doc=""):
        self.filename = filename
        self.__doc__ = doc

    def __set_name__(self, owner, name):
        self.name = name

    def __get__(self, run, owner=None):
        if run is None:
            return self
        cache = run._cache
        if self.name not in cache:
            cache[self.name] = read_table(run._need(self.filename))
        return cache[self.name]


class Run:
    """One run directory written by `shearzone run` (or shearzone.run()).

    run.config       the resolved config.toml as nested dicts (SI values)
    run.results      results.json as a dict (NaN written as null is None)
    run.timeseries   pandas DataFrame: t [s], lambda [rad], kinetic_energy [J], ...
    run.profile      DataFrame: z, R_c, R_c_err, W, W_err [m], r2, valid per height
    run.segregation  DataFrame: axis ('r' or 'z'), lo, hi, center [m], p_A, p_B
    run.blocks       DataFrame: the main window's blocks (docs/analysis.md, "Windows and error bars")
    run.block_profiles  DataFrame: window, z, R_c, W, ... of every block
    run.evolution    DataFrame: the lambda-resolved series (W, R_c, mu, species' mean r and z per window)
    run.fields       Fields: the coarse-grained fields as (n_z, n_r) grids
    run.snapshots    Snapshots: the particle snapshots (positions, velocities, species)
    run.samples      list of Sample: the coarse-graining samples (particles and contacts)
    run.log          log.txt as text

    A file the run does not hold raises MissingOutput (a FileNotFoundError)
    when asked for; run.has("profile.csv") tells beforehand.
    """

    timeseries = _Table("timeseries.csv", "timeseries.csv as a DataFrame (units in .attrs['units'])")
    profile = _Table("profile.csv", "profile.csv (shear band per height) as a DataFrame")
    segregation = _Table("segregation.csv", "segregation.csv (p(r), p(z) per species) as a DataFrame")
    blocks = _Table("blocks.csv", "blocks.csv (the main window's blocks: W, R_c, mu, species means) as a DataFrame")
    block_profiles = _Table("block_profiles.csv", "block_profiles.csv (every block's band fit per height) as a DataFrame")
    evolution = _Table("evolution.csv", "evolution.csv (W, R_c, mu, species means per lambda window) as a DataFrame")

    def __init__(self, path):
        self.path = os.fspath(path)
        if not os.path.isdir(self.path):
            raise FileNotFoundError("%s is not a run directory" % self.path)
        self._cache = {}

    def __repr__(self):
        return "shearzone.Run(%r)" % self.path

    @property
    def name(self):
        return os.path.basename(os.path.normpath(self.path))

    def file(self, name):
        """The path of one of the run's files (whether or not it exists)."""
        return os.path.join(self.path, name)

    def has(self, name):
        """Whether the run holds the file `name` (e.g. "profile.csv"), or its gzipped copy."""
        return os.path.exists(self.file(name)) or os.path.exists(self.file(name) + ".gz")

    def _need(self, name):
        p = self.file(name)
        if not os.path.exists(p):
            # A study archive keeps some tables gzipped (docs/study.md, "Archive");
            # pandas reads them as they are.
            if os.path.exists(p + ".gz"):
                return p + ".gz"
            raise MissingOutput("run %s has no %s" % (self.path, name))
        return p

    def table(self, name):
        """Any CSV table of the run by file name (e.g. "profile.csv"), as a DataFrame."""
        return read_table(self._need(name))

    @functools.cached_property
    def config(self):
        """config.toml (the resolved config: every value a plain SI number, or "auto")."""
        with open(self._need("config.toml"), "rb") as fh:
            return tomllib.load(fh)

    @functools.cached_property
    def results(self):
        """results.json as a dict."""
        with open(self._need("results.json")) as fh:
            return json.load(fh)

    @property
    def digest(self):
        """results.json's final_state_digest (None while the run is not finished)."""
        return self.results.get("final_state_digest") if self.has("results.json") else None

    @property
    def finished(self):
        return self.digest is not None

    @property
    def log(self):
        with open(self._need("log.txt")) as fh:
            return fh.read()

    @functools.cached_property
    def fields(self):
        """The coarse-grained fields (fields.h5, else fields.csv)."""
        if self.has("fields.h5"):
            return Fields.from_h5(self.file("fields.h5"))
        return Fields.from_csv(self._need("fields.csv"))

    @functools.cached_property
    def snapshots(self):
        """The particle snapshots of snapshots.pvd, in time order."""
        return Snapshots(self._need("snapshots.pvd"))

    @functools.cached_property
    def samples(self):
        """The coarse-graining samples (samples/*.h5), in the order they were taken."""
        d = self._need("samples")
        return [Sample(os.path.join(d, f)) for f in sorted(os.listdir(d)) if f.endswith(".h5")]


def _text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


class Fields:
    """Coarse-grained fields on the analysis grid (docs/analysis.md).

    fields.r, fields.z   node coordinates [m], 1-D (n_r,), (n_z,)
    fields["omega"]      an (n_z, n_r) array, row iz at height z[iz], column ir at r[ir]
    fields.units         {name: SI unit}, e.g. units["omega"] == "rad/s"
    fields.names         the field names; fields.meta the grid's scalars (kernel_width, samples, ...)

    From fields.h5 each field is read when first indexed; from fields.csv
    (older runs) the table is read at once.
    """

    def __init__(self, r, z, units, loader, meta=None):
        self.r = np.asarray(r, dtype=float)
        self.z = np.asarray(z, dtype=float)
        self.units = dict(units)
        self.meta = dict(meta or {})
        self._loader = loader
        self._cache = {}

    @property
    def names(self):
        return list(self.units)

    @property
    def shape(self):
        return (self.z.size, self.r.size)

    def __contains__(self, name):
        return name in self.units

    def __iter__(self):
        return iter(self.units)

    def __getitem__(self, name):
        if name not in self.units:
            raise KeyError("no field %r (fields: %s)" % (name, ", ".join(self.units)))
        if name not in self._cache:
            self._cache[name] = self._loader(name)
        return self._cache[name]

    def has(self, *names):
        return all(n in self.units for n in names)

    def r_edges(self):
        """The radial extent of the grid's cells [m]: (r[0] - h/2, r[-1] + h/2)."""
        h = self.r[1] - self.r[0] if self.r.size > 1 else 0.0
        return self.r[0] - 0.5 * h, self.r[-1] + 0.5 * h

    def material_mask(self):
        """True where there is material: density above half its bulk value
        (the median of the nonzero density), and not above the highest height
        whose median density passes that test. The second condition drops
        kernel tails above the free surface near the axis, where the 1/r of
        the axisymmetric weight inflates them (docs/analysis.md)."""
        rho = self["density"]
        pos = rho[np.isfinite(rho) & (rho > 0)]
        if pos.size == 0:
            return np.zeros_like(rho, dtype=bool)
        dense = np.isfinite(rho) & (rho > 0.5 * np.median(pos))
        rows = np.nonzero(np.nanmedian(np.where(np.isfinite(rho), rho, 0), axis=1) > 0.5 * np.median(pos))[0]
        if rows.size:
            dense[rows.max() + 1:, :] = False
        return dense

    @classmethod
    def from_h5(cls, path):
        with h5py.File(path, "r") as h:
            r, z = h["r"][()], h["z"][()]
            nz, nr = (int(n) for n in h["shape"][()])
            names = sorted(k[len("field."):] for k in h.keys() if k.startswith("field."))
            units = {n: _text(h.attrs.get("unit." + n, "")) for n in names}
            meta = {k: h[k][()][0] for k in h.keys() if not k.startswith("field.") and k not in ("r", "z", "shape")
                    and h[k].shape == (1,)}
            meta.update({k: _text(v) for k, v in h.attrs.items() if not k.startswith("unit.")})

        def load(name):
            with h5py.File(path, "r") as h:
                return h["field." + name][()].reshape(nz, nr)

        return cls(r, z, units, load, meta)

    @classmethod
    def from_csv(cls, path):
        table = read_table(path)
        r = np.unique(table["r"].to_numpy())
        z = np.unique(table["z"].to_numpy())
        ir = np.searchsorted(r, table["r"].to_numpy())
        iz = np.searchsorted(z, table["z"].to_numpy())
        grids = {}
        for name in table.columns:
            v = table[name].to_numpy()
            if name in ("r", "z") or v.dtype.kind not in "fi":
                continue
            a = np.full((z.size, r.size), np.nan)
            a[iz, ir] = v
            grids[name] = a
        units = {n: table.attrs["units"].get(n, "") for n in grids}
        return cls(r, z, units, grids.__getitem__)


class Snapshot:
    """One particle snapshot (.vtu, or a .pvtu and its pieces): arrays read
    when first asked for, in the file's particle order (ids give each
    particle's identity).

    positions, velocities [m/s], angular_velocities [rad/s]: (N, 3) arrays;
    radius [m]; species (0 = A, 1 = B); fixed (0 free, 1 glued turning, 2 glued still); ids.
    time [s] and lambda_ [rad] of the snapshot.
    """

    _ARRAYS = {"positions": "Points", "velocities": "velocity", "angular_velocities": "angular_velocity",
               "radius": "radius", "species": "species", "fixed": "fixed", "ids": "id"}

    def __init__(self, path, time=None):
        self.path = path
        self._time = time
        self._layout = None
        self._cache = {}

    def __repr__(self):
        return "shearzone.Snapshot(%r)" % self.path

    def _files(self):
        # A .pvtu (a run on several MPI ranks) is its pieces, in order.
        return _vtu.pieces(self.path) if self.path.endswith(".pvtu") else [self.path]

    def _arrays(self):
        if self._layout is None:
            self._layout = [_vtu.read_layout(f) for f in self._files()]
        return self._layout[0]

    def array(self, vtk_name):
        """Any array of the file by its VTK name."""
        if vtk_name not in self._cache:
            arrays = self._arrays()[0]
            if vtk_name not in arrays:
                raise KeyError("%s has no array %r (%s)" % (self.path, vtk_name, ", ".join(arrays)))
            parts = [_vtu.read_array(f, lay[0][vtk_name]) for f, lay in zip(self._files(), self._layout)]
            self._cache[vtk_name] = parts[0] if len(parts) == 1 else np.concatenate(parts)
        return self._cache[vtk_name]

    def __getattr__(self, name):
        if name in Snapshot._ARRAYS:
            return self.array(Snapshot._ARRAYS[name])
        raise AttributeError(name)

    @property
    def time(self):
        fd = self._arrays()[1]
        return float(fd["TimeValue"]) if "TimeValue" in fd else self._time

    @property
    def lambda_(self):
        fd = self._arrays()[1]
        return float(fd["lambda"]) if "lambda" in fd else None

    def __len__(self):
        return len(self.ids)


class Snapshots(list):
    """The Snapshots listed in a snapshots.pvd, in its order (time order)."""

    def __init__(self, pvd):
        base = os.path.dirname(pvd)
        root = ET.parse(pvd).getroot()
        super().__init__(Snapshot(os.path.join(base, d.get("file")), float(d.get("timestep")))
                         for d in root.iter("DataSet"))

    @property
    def times(self):
        """The snapshots' times [s] as the .pvd lists them."""
        return np.array([s._time for s in self])


class Sample:
    """One coarse-graining sample (samples/sample_*.h5, docs/analysis.md): the
    particles and contacts the fields were averaged from.

    particles(): dict of x, v, w (N, 3), radius, mass, species, fixed;
    contacts(): dict of i, j (j = -1 for a wall), force on i (M, 3), a, b (branch ends, M x 3) [SI].
    """

    def __init__(self, path):
        self.path = path

    def __repr__(self):
        return "shearzone.Sample(%r)" % self.path

    def _group(self, group):
        out = {}
        with h5py.File(self.path, "r") as h:
            for k, d in h[group].items():
                a = d[()]
                out[k] = a.reshape(-1, 3) if k in ("x", "v", "w", "a", "b", "force") else a
        return out

    def particles(self):
        return self._group("particles")

    def contacts(self):
        return self._group("contacts")

    @functools.cached_property
    def lambda_(self):
        with h5py.File(self.path, "r") as h:
            return float(h["lambda"][0])

    @functools.cached_property
    def time(self):
        with h5py.File(self.path, "r") as h:
            return float(h["time"][0])
