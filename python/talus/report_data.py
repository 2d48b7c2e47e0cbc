"""The data of the report's assembly viewer (talus.report): the snapshots of a run as compact JSON.

Every snapshot is read through talus.load (talus.vtk), whatever the files' encoding. Coordinates are
stored as integers in units of `scale` metres (a 1/50,000 of the sample's extent, well below what a pixel
of the viewer shows), measured from `origin`; stresses and forces with four significant digits. Each
snapshot carries the history row nearest in time (its stage, axial strain and sin φ), so the viewer marks
its point on the stress-strain curve.
"""
import math

import numpy as np

from .plot.common import column

# At most this many snapshots go into the page (evenly spaced, the first, the last and the first of the
# loading stage always among them): the demo's 110 snapshots of 200 particles make about 3 MB.
MAX_SNAPSHOTS = 150
# Coordinates in units of the sample's extent / GRID.
GRID = 50000
LOADING_STAGES = ("shear", "compression")


def _sig(x, digits=4):
    """A float rounded to `digits` significant digits (None for NaN or inf: JSON has no NaN)."""
    x = float(x)
    if not math.isfinite(x):
        return None
    return 0.0 if x == 0.0 else float("{:.{}g}".format(x, digits))


def _choose(n, keep, limit=MAX_SNAPSHOTS):
    """Indices of at most `limit` of n snapshots, evenly spaced, with those in `keep` always in."""
    if n <= limit:
        return list(range(n))
    picked = set(int(round(k)) for k in np.linspace(0, n - 1, limit - len(keep)))
    return sorted(picked | set(keep))


def _nearest_rows(history, times):
    """For each snapshot time, the index of the history row nearest in time (None without a history)."""
    t = column(history, "time_s")
    ok = np.flatnonzero(np.isfinite(t))
    if ok.size == 0:
        return [None] * len(times)
    order = ok[np.argsort(t[ok], kind="stable")]
    ts = t[order]
    out = []
    for x in times:
        k = int(np.searchsorted(ts, x))
        cands = [c for c in (k - 1, k) if 0 <= c < ts.size]
        out.append(int(order[min(cands, key=lambda c: abs(ts[c] - x))]))
    return out


def _centroid(poly):
    """Area centroid of a polygon ((k, 2) array, m); the vertex mean for a degenerate one."""
    x, y = poly[:, 0], poly[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    a = cross.sum() / 2.0
    if abs(a) < 1e-30:
        return poly.mean(axis=0)
    return np.array([((x + xn) * cross).sum() / (6 * a), ((y + yn) * cross).sum() / (6 * a)])


def _cell(pd, name, n, default=0):
    v = pd.cell_data.get(name)
    if v is None or len(v) != n:
        return np.full(n, default)
    return np.asarray(v)


def _mean_stress(pd, n):
    if "mean_stress" in pd.cell_data and len(pd.cell_data["mean_stress"]) == n:
        return np.asarray(pd.cell_data["mean_stress"], dtype=float)
    s = pd.cell_data.get("stress")
    if s is not None and len(s) == n and np.ndim(s) == 2:
        return 0.5 * (s[:, 0] + s[:, 1])
    return np.full(n, np.nan)


def _row_values(history, row):
    """Stage, step, axial strain and sin φ of a history row (None where empty or without a row)."""
    if row is None:
        return None, None, None, None
    stage = str(history["stage"].iloc[row]) if "stage" in history else None
    step = column(history, "step")[row]

    def val(name):
        return _sig(column(history, name)[row], 6)

    return stage, (int(step) if math.isfinite(step) else None), val("axial_strain"), val("sin_phi")


def _snapshot(snap, to_int, history, row):
    """One snapshot as the viewer reads it."""
    pd = snap.particles()
    polys = pd.polygons()
    n = len(polys)
    stage, step, strain, sin_phi = _row_values(history, row)
    cent = np.array([_centroid(p) for p in polys]) if n else np.zeros((0, 2))
    out = {
        "time_s": _sig(snap.time_s, 8) if snap.time_s is not None else None,
        "stage": stage, "step": step, "axial_strain": strain, "sin_phi": sin_phi,
        "id": [int(v) for v in _cell(pd, "id", n, -1)],
        "gen": [int(v) for v in _cell(pd, "generation", n)],
        "boundary": [int(v) for v in _cell(pd, "boundary", n)],
        "stress": [_sig(v) for v in _mean_stress(pd, n)],
        "poly": [to_int(p).ravel().tolist() for p in polys],
        "c": to_int(cent).ravel().tolist(),
        "seg": [], "force": [], "wall": [],
    }
    contacts = snap.contacts()
    if contacts is not None:
        seg = contacts.segments()
        m = len(seg)
        out["seg"] = to_int(seg.reshape(-1, 2)).ravel().tolist()
        out["force"] = [_sig(v) for v in _cell(contacts, "normal_force_n", m, 0.0)]
        out["wall"] = [int(v) for v in _cell(contacts, "wall_contact", m)]
    return out


def _history_curve(history):
    """The loading stage's rows for the curve: axial strain, sin φ, volumetric strain."""
    if history is None or "stage" not in history:
        return None
    rows = history["stage"].isin(LOADING_STAGES).to_numpy()
    eps = column(history, "axial_strain")[rows]
    if not np.any(np.isfinite(eps)):
        return None
    curve = {}
    for name in ("step", "axial_strain", "sin_phi", "volumetric_strain", "q_pa", "breakage_percent"):
        curve[name] = [_sig(v, 6) for v in column(history, name)[rows]]
    return curve


def viewer_data(run):
    """The viewer's data of a talus.Run (None when it has no snapshots)."""
    snaps = run.snapshots
    if not snaps:
        return None
    history = run.history
    rows = _nearest_rows(history, [s.time_s for s in snaps]) if history is not None else [None] * len(snaps)
    stages = [_row_values(history, r)[0] for r in rows]
    first_loading = [k for k, s in enumerate(stages) if s in LOADING_STAGES][:1]
    picked = _choose(len(snaps), [0, len(snaps) - 1] + first_loading)
    # The grid: from the first, loosest snapshot (the largest extent) and the last.
    pts = np.concatenate([snaps[k].particles().points for k in (0, len(snaps) - 1)])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    scale = float(max(hi - lo)) / GRID or 1e-9
    origin = lo

    def to_int(a):
        return np.rint((np.asarray(a, dtype=float) - origin) / scale).astype(np.int64)

    frames = [_snapshot(snaps[k], to_int, history, rows[k]) for k in picked]
    stress = np.array([v for f in frames for v in f["stress"] if v is not None], dtype=float)
    summary = run.summary or {}
    return {
        "scale": scale,
        "origin": [float(origin[0]), float(origin[1])],
        "snapshots": frames,
        "n_snapshots_in_run": len(snaps),
        "stress_max": _sig(np.percentile(stress, 98)) if stress.size else None,
        "curve": _history_curve(history),
        "peak": {"axial_strain": _sig(summary.get("axial_strain_at_phi_max", float("nan")), 6),
                 "phi_max_deg": _sig(summary.get("phi_max_deg", float("nan")), 6)},
    }
