"""Readers for Talus result folders: history.csv, particles_final.csv, summary.json, psd_*.csv and the
VTK snapshots in vtk/ (series.pvd and the ASCII .vtp files that src/io/vtk_writer.cpp writes).

Only numpy and the standard library: run with Debian's /usr/bin/python3.
"""
import csv
import json
import os
import xml.etree.ElementTree as ET

import numpy as np

# Columns that hold text; every other column is read as numbers.
TEXT_COLUMNS = ("stage",)


def _number(text):
    try:
        return float(text)
    except ValueError:
        return np.nan


def read_history(folder):
    """history.csv as a dict of column name -> numpy array (empty cells are NaN); 'stage' stays text."""
    with open(os.path.join(folder, "history.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    cols = {}
    if not rows:
        return cols
    for name in rows[0].keys():
        # A short row (a run cut off mid-line) gives None for the cells it lacks.
        cells = [r.get(name) or "" for r in rows]
        if name in TEXT_COLUMNS:
            cols[name] = np.array(cells)
        else:
            cols[name] = np.array([_number(c) if c != "" else np.nan for c in cells])
    return cols


def column(h, name):
    """A history column, or NaNs of the history's length when the column is missing."""
    if name in h:
        return h[name]
    n = len(next(iter(h.values()))) if h else 0
    return np.full(n, np.nan)


def has_data(values):
    return values.size > 0 and not np.all(np.isnan(values))


def read_particles(folder, name="particles_final.csv"):
    """List of dicts with id, parent_id, generation, area_m2, min_feret_m and 'polygon' (n x 2 array)."""
    out = []
    with open(os.path.join(folder, name), newline="") as f:
        for r in csv.DictReader(f):
            xy = np.array([float(v) for v in r["vertices"].split()]).reshape(-1, 2)
            out.append({
                "id": int(r["id"]),
                "parent_id": int(r["parent_id"]),
                "generation": int(r["generation"]),
                "area_m2": float(r["area_m2"]),
                "min_feret_m": float(r["min_feret_m"]),
                "polygon": xy,
            })
    return out


def read_summary(folder):
    path = os.path.join(folder, "summary.json")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return json.load(f)


def read_psd(folder, name):
    """A grading curve file as (sieve_size_m, percent_passing) arrays sorted by size, or None if absent."""
    path = os.path.join(folder, name)
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    size = np.array([_number(r.get("sieve_size_m") or "") for r in rows])
    passing = np.array([_number(r.get("percent_passing") or "") for r in rows])
    order = np.argsort(size)
    return size[order], passing[order]


def read_series(folder):
    """The snapshots listed in vtk/series.pvd, sorted by time.

    Returns a list of dicts {'time': seconds, 'particles': path or None, 'contacts': path or None};
    part 0 is the particles file and part 1 the contacts file, as src/io/vtk_writer.cpp writes them.
    An absent or unreadable series gives an empty list.
    """
    vtk_dir = os.path.join(folder, "vtk")
    path = os.path.join(vtk_dir, "series.pvd")
    if not os.path.exists(path):
        return []
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError:
        return []
    by_time = {}
    for ds in root.iter("DataSet"):
        t = _number(ds.get("timestep", ""))
        key = {"0": "particles", "1": "contacts"}.get(ds.get("part", "0"))
        if key is None or np.isnan(t) or not ds.get("file"):
            continue
        # Two snapshots may share a time (two outputs within one step); their file stamp tells them apart.
        stamp = ds.get("file").rsplit("_", 1)[-1]
        entry = by_time.setdefault((t, stamp), {"time": t, "particles": None, "contacts": None})
        entry[key] = os.path.join(vtk_dir, ds.get("file"))
    return [by_time[k] for k in sorted(by_time)]


def _data_array(elem):
    """One ASCII DataArray as a numpy array, shaped (n, components) when it has several components."""
    values = np.array((elem.text or "").split(), dtype=float)
    comps = int(elem.get("NumberOfComponents", "1"))
    return values.reshape(-1, comps) if comps > 1 else values


def _cells(piece, tag):
    """Connectivity and offsets of the Polys or Lines of a piece (empty arrays when absent)."""
    node = piece.find(tag)
    conn = np.zeros(0, dtype=np.int64)
    offsets = np.zeros(0, dtype=np.int64)
    if node is not None:
        for a in node.findall("DataArray"):
            if a.get("Name") == "connectivity":
                conn = _data_array(a).astype(np.int64)
            elif a.get("Name") == "offsets":
                offsets = _data_array(a).astype(np.int64)
    return conn, offsets


def read_vtp(path):
    """An ASCII VTK PolyData file.

    Returns a dict with 'points' (n x 3), 'polys' and 'lines' (each a (connectivity, offsets) pair),
    'cell_data' and 'point_data' (dicts of name -> array; arrays with several components are n x k).
    """
    piece = ET.parse(path).getroot().find("PolyData/Piece")
    if piece is None:
        raise ValueError(path + ": no PolyData/Piece")
    pts = piece.find("Points/DataArray")
    points = _data_array(pts).reshape(-1, 3) if pts is not None else np.zeros((0, 3))
    out = {"points": points, "polys": _cells(piece, "Polys"), "lines": _cells(piece, "Lines")}
    for key, tag in (("cell_data", "CellData"), ("point_data", "PointData")):
        node = piece.find(tag)
        arrays = node.findall("DataArray") if node is not None else []
        out[key] = {a.get("Name"): _data_array(a) for a in arrays}
    return out


def vtp_polygons(vtp):
    """The polygons of a PolyData as a list of (n x 2) arrays of x, y."""
    conn, offsets = vtp["polys"]
    xy = vtp["points"][:, :2]
    starts = np.concatenate(([0], offsets[:-1])) if offsets.size else offsets
    return [xy[conn[a:b]] for a, b in zip(starts, offsets)]


def vtp_segments(vtp):
    """The two-point lines of a PolyData as an (n, 2, 2) array of end points."""
    conn, offsets = vtp["lines"]
    xy = vtp["points"][:, :2]
    if offsets.size == 0:
        return np.zeros((0, 2, 2))
    # Every line that vtk_writer writes has two points: its last point closes at offsets - 1.
    return np.stack([xy[conn[offsets - 2]], xy[conn[offsets - 1]]], axis=1)
