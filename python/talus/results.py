"""The results of one `talus run` (or `talus fea`, `talus calibrate`) folder, read on first use.

Every quantity is in SI units as the files hold it (m, s, Pa, N, J); stresses are compression positive,
volumetric strain is dilation positive, strains are measured from the start of the shear stage. Columns
are read as the files give them, so columns that a newer talus writes appear without a change here;
docs/python.md lists the current ones.
"""
import functools
import json
import os
import tomllib

import numpy as np
import pandas as pd

from . import vtk


def _csv(path, **kw):
    """A CSV file as a DataFrame, or None when the file does not exist. Empty cells are NaN. Numbers are
    read back to the same doubles the file was written from (pandas' default parser is not exact)."""
    if not os.path.exists(path):
        return None
    with open(path, newline="", encoding="utf-8") as f:
        return pd.read_csv(f, float_precision="round_trip", **kw)


def _json(path):
    if not os.path.exists(path):
        return {}
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def _vertices(text):
    """'x0 y0 x1 y1 ...' (m) as a (k, 2) float array."""
    return np.array(str(text).split(), dtype=float).reshape(-1, 2)


class Snapshot:
    """One VTK snapshot of the assembly: `time_s` (simulation time, s), `stamp` (the file's number, or
    "peak" for the snapshot at the peak of sin φ), `step`, `stage` and `axial_strain` (of the loading
    stage; None outside it or where the run did not record it), and the paths `particles_path`,
    `contacts_path` (None when absent). `particles()` and `contacts()` read the files
    (talus.vtk.PolyData: points in m, polygons, cell and field arrays)."""

    def __init__(self, time_s, stamp, particles_path, contacts_path, step=None, stage=None, axial_strain=None):
        self.time_s = time_s
        self.stamp = stamp
        self.particles_path = particles_path
        self.contacts_path = contacts_path
        self.step = step
        self.stage = stage
        self.axial_strain = axial_strain

    def particles(self):
        return vtk.PolyData(self.particles_path)

    def contacts(self):
        """The contacts file, or None when the snapshot has none."""
        if not self.contacts_path or not os.path.exists(self.contacts_path):
            return None
        return vtk.PolyData(self.contacts_path)

    def __repr__(self):
        return "Snapshot(time_s={!r}, stamp={!r})".format(self.time_s, self.stamp)


class Run:
    """A result folder. Attributes are read from their file the first time they are used.

    history: DataFrame of history.csv, one row per output interval (`stage` text, the rest numbers;
        None without the file).
    breaks: DataFrame of breaks.csv, one row per breakage event (None without the file).
    particles: DataFrame of particles_final.csv; its `vertices` column holds (k, 2) float arrays of the
        polygon's corners in world coordinates (m) instead of the file's text.
    psd_initial, psd_final: DataFrames `sieve_size_m` (m), `percent_passing` (%), by increasing size.
    summary: dict of summary.json ({} without it).
    config: dict of config.resolved.toml (every setting in SI; {} without it).
    snapshots: list of Snapshot in time order (vtk/series.pvd).
    peak_snapshot: the snapshot saved at the peak of sin φ (vtk/particles_peak.vtp), or None.
    result, elements: result.json (dict) and elements.csv (DataFrame) of a `talus fea` folder.
    calibration: DataFrame of calibration.csv of a `talus calibrate` folder (summary is its summary.json).
    Absent files give None ({} for the dicts).
    """

    def __init__(self, folder):
        self.folder = os.fspath(folder)
        if not os.path.isdir(self.folder):
            raise FileNotFoundError("talus.load: {}: not a folder".format(self.folder))

    def path(self, name):
        return os.path.join(self.folder, name)

    @functools.cached_property
    def history(self):
        return _csv(self.path("history.csv"), dtype={"stage": str})

    @functools.cached_property
    def breaks(self):
        return _csv(self.path("breaks.csv"))

    @functools.cached_property
    def particles(self):
        df = _csv(self.path("particles_final.csv"), dtype={"vertices": str})
        if df is not None and "vertices" in df:
            df["vertices"] = [_vertices(v) for v in df["vertices"]]
        return df

    def _psd(self, name):
        df = _csv(self.path(name))
        return None if df is None else df.sort_values("sieve_size_m", kind="stable").reset_index(drop=True)

    @functools.cached_property
    def psd_initial(self):
        return self._psd("psd_initial.csv")

    @functools.cached_property
    def psd_final(self):
        return self._psd("psd_final.csv")

    @functools.cached_property
    def summary(self):
        return _json(self.path("summary.json"))

    @functools.cached_property
    def config(self):
        path = self.path("config.resolved.toml")
        if not os.path.exists(path):
            return {}
        with open(path, "rb") as f:
            return tomllib.load(f)

    @functools.cached_property
    def result(self):
        return _json(self.path("result.json"))

    @functools.cached_property
    def elements(self):
        return _csv(self.path("elements.csv"), dtype={"mode": str})

    @functools.cached_property
    def calibration(self):
        return _csv(self.path("calibration.csv"), dtype={"name": str, "type": str})

    @functools.cached_property
    def snapshots(self):
        return [Snapshot(e["time_s"], e["stamp"], e["particles"], e["contacts"], e["step"], e["stage"],
                         e["axial_strain"])
                for e in vtk.read_series(self.path("vtk"))]

    @functools.cached_property
    def peak_snapshot(self):
        for d in (self.path("vtk"), os.path.join(self.path("vtk"), "peak")):
            p = os.path.join(d, "particles_peak.vtp")
            if os.path.exists(p):
                c = os.path.join(d, "contacts_peak.vtp")
                info = _json(os.path.join(d, "peak.json"))
                return Snapshot(None, "peak", p, c if os.path.exists(c) else None, info.get("step"),
                                None, info.get("axial_strain"))
        return None

    def __repr__(self):
        return "talus.Run({!r})".format(self.folder)


def load(folder):
    """The results in `folder` (a `talus run`, `talus fea` or `talus calibrate` output folder) as a Run."""
    return Run(folder)
