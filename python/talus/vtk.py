"""Readers of the VTK files a run writes into its vtk/ folder (src/io/vtk_writer.cpp).

- `particles_NNNNNN.vtp`: PolyData, one polygon per particle (world coordinates, m), with cell arrays
  `id`, `generation` (0 = an original particle), `broken` (0 | 1), `boundary` (1 for the kinematic
  boundary particles of the biaxial test), `stress` (n x 3: sxx, syy, sxy of the particle's mean stress,
  Pa, compression positive), `mean_stress` (Pa).
- `contacts_NNNNNN.vtp`: PolyData, one two-point line per contact, from the particle's centre to the
  other particle's centre or to the contact point on a wall, with cell arrays `normal_force_n` (N),
  `tangential_force_n` (N), `wall_contact` (0 particle-particle | 1 particle-wall).
- `series.pvd`: the collection; `timestep` is the simulation time (s) of the snapshot, part 0 the
  particles and part 1 the contacts file.

The arrays are read as they are written (ASCII); a reader of other encodings would go here.
"""
import os
import xml.etree.ElementTree as ET

import numpy as np


def _data_array(elem):
    """One DataArray as a numpy array, shaped (n, components) when it has several components."""
    fmt = elem.get("format", "ascii")
    if fmt != "ascii":
        raise ValueError("DataArray {!r}: format {!r} is not read (talus writes ascii)".format(
            elem.get("Name"), fmt))
    kind = np.int64 if elem.get("type", "Float64").startswith(("Int", "UInt")) else float
    values = np.array((elem.text or "").split(), dtype=float).astype(kind)
    comps = int(elem.get("NumberOfComponents", "1"))
    return values.reshape(-1, comps) if comps > 1 else values


def _cells(piece, tag):
    """Connectivity and offsets of the Polys or Lines of a piece (empty arrays when absent)."""
    conn = np.zeros(0, dtype=np.int64)
    offsets = np.zeros(0, dtype=np.int64)
    node = piece.find(tag)
    if node is not None:
        for a in node.findall("DataArray"):
            if a.get("Name") == "connectivity":
                conn = _data_array(a).astype(np.int64)
            elif a.get("Name") == "offsets":
                offsets = _data_array(a).astype(np.int64)
    return conn, offsets


class PolyData:
    """One .vtp file.

    Attributes:
        points: (n, 2) float array, x and y of every point, m (the files' z, always 0, is dropped).
        polys, lines: (connectivity, offsets) int64 arrays of the polygons and of the lines; cell k runs
            over connectivity[offsets[k-1]:offsets[k]].
        cell_data, point_data: dict name -> array (n,) or (n, k) for arrays of k components.
    """

    def __init__(self, path):
        self.path = os.fspath(path)
        piece = ET.parse(self.path).getroot().find("PolyData/Piece")
        if piece is None:
            raise ValueError(self.path + ": no PolyData/Piece")
        pts = piece.find("Points/DataArray")
        xyz = _data_array(pts).reshape(-1, 3) if pts is not None else np.zeros((0, 3))
        self.points = np.ascontiguousarray(xyz[:, :2], dtype=float)
        self.polys = _cells(piece, "Polys")
        self.lines = _cells(piece, "Lines")
        self.cell_data = {}
        self.point_data = {}
        for store, tag in ((self.cell_data, "CellData"), (self.point_data, "PointData")):
            node = piece.find(tag)
            for a in (node.findall("DataArray") if node is not None else []):
                store[a.get("Name")] = _data_array(a)

    def polygons(self):
        """The polygons as a list of (k, 2) arrays of x, y (m), in cell order."""
        conn, offsets = self.polys
        starts = np.concatenate(([0], offsets[:-1])) if offsets.size else offsets
        return [self.points[conn[a:b]] for a, b in zip(starts, offsets)]

    def segments(self):
        """The two-point lines as an (n, 2, 2) array of end points (m)."""
        conn, offsets = self.lines
        if offsets.size == 0:
            return np.zeros((0, 2, 2))
        return np.stack([self.points[conn[offsets - 2]], self.points[conn[offsets - 1]]], axis=1)


def read_series(vtk_dir):
    """The snapshots of vtk_dir/series.pvd sorted by time: a list of dicts {'time_s', 'stamp',
    'particles', 'contacts'} (paths, None when absent). No or an unreadable series.pvd gives []."""
    path = os.path.join(vtk_dir, "series.pvd")
    if not os.path.exists(path):
        return []
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError:
        return []
    entries = {}
    for ds in root.iter("DataSet"):
        key = {"0": "particles", "1": "contacts"}.get(ds.get("part", "0"))
        name = ds.get("file")
        try:
            t = float(ds.get("timestep", ""))
        except ValueError:
            continue
        if key is None or not name:
            continue
        # Two snapshots may share a time (two outputs within one step); their file stamps tell them apart.
        stamp = os.path.splitext(name)[0].rsplit("_", 1)[-1]
        e = entries.setdefault((t, stamp), {"time_s": t, "stamp": stamp, "particles": None, "contacts": None})
        e[key] = os.path.join(vtk_dir, name)
    return [entries[k] for k in sorted(entries)]
