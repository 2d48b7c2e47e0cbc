"""Readers of the VTK files a run writes into its vtk/ folder (src/io/vtk_writer.cpp).

- `particles_NNNNNN.vtp`: PolyData, one polygon per particle (world coordinates, m), with cell arrays
  `id`, `generation` (0 = an original particle), `broken` (0 | 1), `boundary` (1 for the kinematic
  boundary particles of the biaxial test), `stress` (n x 3: sxx, syy, sxy of the particle's mean stress,
  Pa, compression positive), `mean_stress` (Pa), `velocity` (n x 3, m/s, z = 0), `displacement` (n x 3,
  m, z = 0: the centroid's displacement since the start of the loading stage, zero before it) and
  `rotation` (rad, counter-clockwise, since then); field data `step`, `time_s` and, in the loading stage,
  `axial_strain`.
- `contacts_NNNNNN.vtp`: PolyData, one two-point line per contact, from the particle's centre to the
  other particle's centre or to the contact point on a wall, with cell arrays `normal_force_n` (N),
  `tangential_force_n` (N), `wall_contact` (0 particle-particle | 1 particle-wall or particle-membrane | 2 a membrane segment).
- `snapshots.csv`: one row per snapshot: `snapshot` (the NNNNNN), `step`, `time_s`, `stage`,
  `axial_strain` (empty outside the loading stage), the two file names.
- `series.pvd` (time value: the snapshot's number) and `series_STAGE.pvd` (the loading stage's
  snapshots, time value: the axial strain) for ParaView.

Talus writes the arrays binary, appended after the XML and compressed by zlib (VTK's
vtkZLibDataCompressor, UInt64 block headers); the reader also takes uncompressed appended data and the
ASCII files of older runs.
"""
import csv
import os
import re
import xml.etree.ElementTree as ET
import zlib

import numpy as np

_TYPES = {"Int8": "<i1", "UInt8": "<u1", "Int16": "<i2", "UInt16": "<u2", "Int32": "<i4", "UInt32": "<u4",
          "Int64": "<i8", "UInt64": "<u8", "Float32": "<f4", "Float64": "<f8"}


class _Appended:
    """The appended section of a file (raw bytes after the '_' of <AppendedData encoding="raw">) and how
    its blocks are framed (header word type, compressed or not)."""

    def __init__(self, raw, header_type, compressed):
        self.raw = raw
        self.word = np.dtype(_TYPES[header_type])
        self.compressed = compressed

    def words(self, at, n):
        return np.frombuffer(self.raw, dtype=self.word, count=n, offset=at).astype(np.int64)

    def block(self, offset):
        """The decoded bytes of the array at `offset`."""
        w = self.word.itemsize
        if not self.compressed:
            (size,) = self.words(offset, 1)
            return self.raw[offset + w:offset + w + size]
        n_blocks, _, _ = self.words(offset, 3)
        sizes = self.words(offset + 3 * w, n_blocks)
        at = offset + (3 + n_blocks) * w
        parts = []
        for s in sizes:
            parts.append(zlib.decompress(self.raw[at:at + s]))
            at += s
        return b"".join(parts)


def _data_array(elem, appended):
    """One DataArray as a numpy array, shaped (n, components) when it has several components."""
    fmt = elem.get("format", "ascii")
    kind = elem.get("type", "Float64")
    if kind not in _TYPES:
        raise ValueError("DataArray {!r}: type {!r} is not read".format(elem.get("Name"), kind))
    if fmt == "ascii":
        values = np.array((elem.text or "").split(), dtype=float).astype(_TYPES[kind])
    elif fmt == "appended" and appended is not None:
        values = np.frombuffer(appended.block(int(elem.get("offset", "0"))), dtype=_TYPES[kind])
    else:
        raise ValueError("DataArray {!r}: format {!r} is not read (talus writes appended raw data)".format(
            elem.get("Name"), fmt))
    values = values.astype(np.int64) if kind.startswith(("Int", "UInt")) else values.astype(float)
    comps = int(elem.get("NumberOfComponents", "1"))
    return values.reshape(-1, comps) if comps > 1 else values


def _parse(path):
    """The XML root of a VTK file and its appended section (None without one). The raw appended bytes are
    not XML, so the XML part before them is parsed alone."""
    with open(path, "rb") as f:
        data = f.read()
    start = data.find(b"<AppendedData")
    if start < 0:
        return ET.fromstring(data), None
    tag_end = data.index(b">", start)
    encoding = re.search(rb'encoding="([^"]*)"', data[start:tag_end])
    if encoding is None or encoding.group(1) != b"raw":
        raise ValueError(path + ": appended data not in raw encoding")
    body = data.index(b"_", tag_end) + 1
    end = data.rindex(b"</AppendedData>")
    root = ET.fromstring(data[:start] + b"</VTKFile>")
    compressed = root.get("compressor") is not None
    if compressed and root.get("compressor") != "vtkZLibDataCompressor":
        raise ValueError("{}: compressor {} is not read".format(path, root.get("compressor")))
    return root, _Appended(data[body:end], root.get("header_type", "UInt32"), compressed)


def _cells(piece, tag, appended):
    """Connectivity and offsets of the Polys or Lines of a piece (empty arrays when absent)."""
    conn = np.zeros(0, dtype=np.int64)
    offsets = np.zeros(0, dtype=np.int64)
    node = piece.find(tag)
    if node is not None:
        for a in node.findall("DataArray"):
            if a.get("Name") == "connectivity":
                conn = _data_array(a, appended).astype(np.int64)
            elif a.get("Name") == "offsets":
                offsets = _data_array(a, appended).astype(np.int64)
    return conn, offsets


class PolyData:
    """One .vtp file.

    Attributes:
        points: (n, 2) float array, x and y of every point, m (the files' z, always 0, is dropped).
        polys, lines: (connectivity, offsets) int64 arrays of the polygons and of the lines; cell k runs
            over connectivity[offsets[k-1]:offsets[k]].
        cell_data, point_data, field_data: dict name -> array (n,) or (n, k) for arrays of k components.
    """

    def __init__(self, path):
        self.path = os.fspath(path)
        root, appended = _parse(self.path)
        piece = root.find("PolyData/Piece")
        if piece is None:
            raise ValueError(self.path + ": no PolyData/Piece")
        pts = piece.find("Points/DataArray")
        xyz = _data_array(pts, appended).reshape(-1, 3) if pts is not None else np.zeros((0, 3))
        self.points = np.ascontiguousarray(xyz[:, :2], dtype=float)
        self.polys = _cells(piece, "Polys", appended)
        self.lines = _cells(piece, "Lines", appended)
        self.cell_data = {}
        self.point_data = {}
        self.field_data = {}
        for store, node in ((self.cell_data, piece.find("CellData")), (self.point_data, piece.find("PointData")),
                            (self.field_data, root.find("PolyData/FieldData"))):
            for a in (node.findall("DataArray") if node is not None else []):
                store[a.get("Name")] = _data_array(a, appended)

    def polygons(self):
        """The polygons as a list of (k, 2) arrays of x, y (m), in cell order."""
        conn, offsets = self.polys
        starts = np.concatenate(([0], offsets[:-1])) if offsets.size else offsets
        return [self.points[conn[a:b]] for a, b in zip(starts, offsets)]

    def centroids(self):
        """The area centroids of the polygons, (n, 2) in m."""
        out = np.zeros((len(self.polys[1]), 2))
        for k, xy in enumerate(self.polygons()):
            x, y = xy[:, 0], xy[:, 1]
            xn, yn = np.roll(x, -1), np.roll(y, -1)
            cross = x * yn - xn * y
            a = 0.5 * cross.sum()
            out[k] = ((x + xn) * cross).sum() / (6 * a), ((y + yn) * cross).sum() / (6 * a)
        return out

    def segments(self):
        """The two-point lines as an (n, 2, 2) array of end points (m)."""
        conn, offsets = self.lines
        if offsets.size == 0:
            return np.zeros((0, 2, 2))
        return np.stack([self.points[conn[offsets - 2]], self.points[conn[offsets - 1]]], axis=1)


def _number(text, kind=float):
    try:
        return kind(text)
    except (TypeError, ValueError):
        return None


def _from_index(vtk_dir, path):
    """The snapshots listed by snapshots.csv."""
    out = []
    with open(path, newline="", encoding="utf-8") as f:
        for row in csv.DictReader(f):
            out.append({"time_s": _number(row.get("time_s")), "stamp": "{:06d}".format(int(row["snapshot"])),
                        "step": _number(row.get("step"), int), "stage": row.get("stage") or None,
                        "axial_strain": _number(row.get("axial_strain")),
                        "particles": os.path.join(vtk_dir, row["particles_file"]),
                        "contacts": os.path.join(vtk_dir, row["contacts_file"])})
    return out


def _from_pvd(vtk_dir, path):
    """The snapshots of an older run's series.pvd, whose time value was the simulation time."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError:
        return []
    entries = {}
    for ds in root.iter("DataSet"):
        key = {"0": "particles", "1": "contacts"}.get(ds.get("part", "0"))
        name = ds.get("file")
        t = _number(ds.get("timestep", ""))
        if key is None or not name or t is None:
            continue
        # Two snapshots may share a time (two outputs within one step); their file stamps tell them apart.
        stamp = os.path.splitext(name)[0].rsplit("_", 1)[-1]
        e = entries.setdefault((t, stamp), {"time_s": t, "stamp": stamp, "step": None, "stage": None,
                                            "axial_strain": None, "particles": None, "contacts": None})
        e[key] = os.path.join(vtk_dir, name)
    return [entries[k] for k in sorted(entries)]


def read_series(vtk_dir):
    """The snapshots of vtk_dir in the order they were written: a list of dicts {'time_s', 'stamp',
    'step', 'stage', 'axial_strain', 'particles', 'contacts'} (paths; None where unknown), from
    snapshots.csv (or an older run's series.pvd). No index, or an unreadable one, gives []."""
    index = os.path.join(vtk_dir, "snapshots.csv")
    if os.path.exists(index):
        return _from_index(vtk_dir, index)
    pvd = os.path.join(vtk_dir, "series.pvd")
    return _from_pvd(vtk_dir, pvd) if os.path.exists(pvd) else []
