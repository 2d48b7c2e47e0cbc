"""Where a biaxial sample shears: the particles' displacement trajectories over the shear stage, and at
the peak of sin φ and at the end of shear the non-affine displacement, the rotation and the local shear
strain of every particle. Each function takes a talus.Run and returns its Figure.

The fields come from the snapshots (vtk/particles_*.vtp): `displacement` (m) and `rotation` (rad) are
measured from each particle's state at the start of shear (a fragment inherits its parent's, see
docs/outputs.md). Broken particles, fragments (generation > 0) and particles that break later in the
run (their id is a parent_id of breaks.csv), are outlined in red.
"""
import numpy as np
from matplotlib import colormaps
from matplotlib.cm import ScalarMappable
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.colors import Normalize
from matplotlib.lines import Line2D

from .biaxial import case_label, shear_rows
from .common import column, figure

BROKEN_EDGE = "red"
# The rotation map's colour range: ± this percentile of |rotation| over both pictures, so that a few small
# fragments spinning far more than the rest do not wash the map out (those beyond it are saturated).
ROTATION_PERCENTILE = 98.0
OUTLINE_GREY = "0.8"
# Neighbours of a particle for its local deformation gradient: centroids within this many median particle
# sizes in the reference (start of shear) configuration.
NEIGHBOUR_RADIUS = 2.0
MIN_NEIGHBOURS = 3


def has_fields(run):
    """Whether the run's shear snapshots carry the displacement and rotation fields (older runs do not)."""
    snaps = shear_snapshots(run)
    return bool(snaps) and "displacement" in snaps[0].particles().cell_data


def shear_snapshots(run):
    """The snapshots of the shear stage in order (those with an axial strain; the start of shear first)."""
    return [s for s in run.snapshots if s.particles_path and s.axial_strain is not None]


def moments(run):
    """{'peak', 'end'} -> (Snapshot, strain in %) of the two pictures: the snapshot saved at the peak of
    sin φ (else the shear snapshot nearest the peak's strain) and the last snapshot of shear."""
    snaps = shear_snapshots(run)
    out = {}
    peak = run.peak_snapshot
    if peak is None and snaps:
        h = run.history
        rows = shear_rows(h)
        sp = column(h, "sin_phi")[rows]
        if np.isfinite(sp).any():
            ea = column(h, "axial_strain")[rows][int(np.nanargmax(sp))]
            peak = min(snaps, key=lambda s: abs(s.axial_strain - ea))
    if peak is not None and peak.axial_strain is not None:
        out["peak"] = (peak, 100.0 * peak.axial_strain)
    if snaps:
        out["end"] = (snaps[-1], 100.0 * snaps[-1].axial_strain)
    return out


def broken_ids(run):
    """Ids of the particles that broke at some time of the run (breaks.csv's parent_id)."""
    b = run.breaks
    if b is None or "parent_id" not in b:
        return np.zeros(0, dtype=np.int64)
    return b["parent_id"].to_numpy(dtype=np.int64)


def load_fields(run, snapshot):
    """One snapshot's particles: polygons (mm), centroids (mm), id, generation, boundary, displacement
    (mm) and rotation (rad) and whether each is broken (a fragment, or a particle that breaks later)."""
    p = snapshot.particles()
    cd = p.cell_data
    n = len(p.polys[1])
    ids = np.asarray(cd["id"], dtype=np.int64)
    gen = np.asarray(cd.get("generation", np.zeros(n)), dtype=int)
    disp = np.asarray(cd.get("displacement", np.zeros((n, 3))), dtype=float)[:, :2]
    return {"polys": [1e3 * xy for xy in p.polygons()], "centroid": 1e3 * p.centroids(), "id": ids,
            "generation": gen, "boundary": np.asarray(cd.get("boundary", np.zeros(n))).astype(bool),
            "displacement": 1e3 * disp, "rotation": np.asarray(cd.get("rotation", np.zeros(n)), dtype=float),
            "broken": (gen > 0) | np.isin(ids, broken_ids(run))}


def lateral_strain_at(run, axial_strain):
    """The lateral strain (fraction, compression positive) of the history's shear rows at an axial strain."""
    h = run.history
    rows = shear_rows(h)
    ea, el = column(h, "axial_strain")[rows], column(h, "lateral_strain")[rows]
    ok = np.isfinite(ea) & np.isfinite(el)
    if not ok.any():
        return 0.0
    order = np.argsort(ea[ok], kind="stable")
    return float(np.interp(axial_strain, ea[ok][order], el[ok][order]))


def nonaffine(fields, axial_strain, lateral_strain):
    """Displacement minus the affine field of the boundary's strains (mm): u − [(F − I)(X − X̄) + ū], with
    F = diag(1 − ε_l, 1 − ε_a) the sample's stretch since the start of shear, X = x − u each particle's
    centroid then, X̄ and ū the means over the particles (the sample's rigid translation)."""
    u = fields["displacement"]
    x0 = fields["centroid"] - u
    stretch = np.array([-lateral_strain, -axial_strain])  # F − I, diagonal
    affine = (x0 - x0.mean(axis=0)) * stretch + u.mean(axis=0)
    return u - affine


def local_shear_strain(fields):
    """Each particle's local maximum shear strain (engineering, ε1 − ε2 of the small-strain tensor) from
    the least-squares deformation gradient of its neighbours: F minimises Σ_j |Δx_j − F ΔX_j|² over the
    particles j whose centroids were within NEIGHBOUR_RADIUS median sizes at the start of shear (ΔX the
    offsets then, Δx now), F = (Σ Δx ΔXᵀ)(Σ ΔX ΔXᵀ)⁻¹. NaN with fewer than MIN_NEIGHBOURS neighbours or
    neighbours nearly on a line."""
    u = fields["displacement"]
    x = fields["centroid"]
    x0 = x - u
    sizes = np.array([np.sqrt(4.0 * abs(_area(p)) / np.pi) for p in fields["polys"]])
    radius = NEIGHBOUR_RADIUS * float(np.median(sizes)) if sizes.size else 0.0
    gamma = np.full(len(x), np.nan)
    for i in range(len(x)):
        d0 = x0 - x0[i]
        near = (np.hypot(d0[:, 0], d0[:, 1]) <= radius)
        near[i] = False
        if near.sum() < MIN_NEIGHBOURS:
            continue
        dX, dx = d0[near], (x - x[i])[near]
        a = dX.T @ dX
        if np.linalg.cond(a) > 1e6:
            continue
        f = (dx.T @ dX) @ np.linalg.inv(a)
        e = 0.5 * (f + f.T) - np.eye(2)
        gamma[i] = 2.0 * np.hypot(0.5 * (e[0, 0] - e[1, 1]), e[0, 1])
    return gamma


def _area(xy):
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _frame_axes(ax, polys):
    pts = np.concatenate(polys) if polys else np.zeros((1, 2))
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.02 * float(max(hi - lo))
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")


def _particles(ax, fields, values, cmap, norm):
    """The particles filled by `values` (NaN: light grey), broken ones outlined in red."""
    colours = cmap(norm(np.nan_to_num(values)))
    colours[~np.isfinite(values)] = (0.85, 0.85, 0.85, 1.0)
    edges = np.where(fields["broken"][:, None], np.array([[1.0, 0.0, 0.0, 1.0]]), np.array([[0, 0, 0, 1.0]]))
    widths = np.where(fields["broken"], 1.2, 0.25)
    coll = PolyCollection(fields["polys"], facecolors=colours, edgecolors=edges, linewidths=widths)
    ax.add_collection(coll)
    return coll


def _legend(ax, extra=()):
    handles = [Line2D([], [], color=BROKEN_EDGE, lw=1.5, label="broken (fragment, or breaks later)"), *extra]
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8, frameon=False)


def trajectories(run):
    """shear_trajectories: every particle's centroid path over the shear stage (one line per particle,
    from the snapshots of the stage), drawn over the sample at the start of shear; the paths of broken
    particles in red, those of the boundary ring in grey."""
    snaps = shear_snapshots(run)
    paths = {}
    kind = {}
    breaks = set(broken_ids(run).tolist())
    for s in snaps:
        p = s.particles()
        cd = p.cell_data
        ids = np.asarray(cd["id"], dtype=np.int64)
        gen = np.asarray(cd.get("generation", np.zeros(len(ids))), dtype=int)
        bnd = np.asarray(cd.get("boundary", np.zeros(len(ids)))).astype(bool)
        for i, c, g, b in zip(ids.tolist(), 1e3 * p.centroids(), gen, bnd):
            paths.setdefault(i, []).append(c)
            kind[i] = "boundary" if b else ("broken" if g > 0 or i in breaks else "intact")
    lines = {k: [np.array(v) for i, v in paths.items() if len(v) >= 2 and kind[i] == k]
             for k in ("intact", "broken", "boundary")}
    fig, ax = figure(figsize=(7, 7.6))
    start = snaps[0].particles() if snaps else None
    polys = [1e3 * xy for xy in start.polygons()] if start is not None else []
    ax.add_collection(PolyCollection(polys, facecolors="none", edgecolors=OUTLINE_GREY, linewidths=0.4))
    styles = {"intact": ("k", 0.8), "broken": (BROKEN_EDGE, 1.0), "boundary": ("0.55", 0.8)}
    for k, segs in lines.items():
        if segs:
            ax.add_collection(LineCollection(segs, colors=styles[k][0], linewidths=styles[k][1]))
    _frame_axes(ax, polys + [seg for segs in lines.values() for seg in segs])
    n = sum(len(v) for v in lines.values())
    end = 100.0 * snaps[-1].axial_strain if snaps else 0.0
    ax.set_title("{}\ndisplacement trajectories from the start of shear to εa = {:.2f} % ({} particles, {} "
                 "snapshots)".format(case_label(run), end, n, len(snaps)), fontsize=10)
    _legend(ax, [Line2D([], [], color="k", lw=1, label="intact particle"),
                 Line2D([], [], color="0.55", lw=1, label="boundary ring"),
                 Line2D([], [], color=OUTLINE_GREY, lw=1, label="particles at the start of shear")])
    return fig


def _two_panels(run):
    """A figure with the peak and end pictures side by side (or one, when the run has one)."""
    m = moments(run)
    fig, axes = figure(1, max(len(m), 1), figsize=(6.5 * max(len(m), 1), 7), squeeze=False)
    return fig, list(axes[0]), [(k, *m[k]) for k in ("peak", "end") if k in m]


def _panel_title(ax, moment, strain, what):
    name = "peak of sin φ" if moment == "peak" else "end of shear"
    ax.set_title("{}: {} at εa = {:.2f} %".format(what, name, strain), fontsize=10)


def nonaffine_map(run):
    """shear_nonaffine: at the peak and at the end of shear, each particle filled by the magnitude of its
    non-affine displacement (mm) with an arrow of it at its centroid (arrows to one scale in both)."""
    fig, axes, panels = _two_panels(run)
    data = []
    for moment, snap, strain in panels:
        f = load_fields(run, snap)
        ea = snap.axial_strain
        data.append((f, nonaffine(f, ea, lateral_strain_at(run, ea))))
    top = max((float(np.hypot(*na.T).max(initial=0.0)) for _, na in data), default=0.0) or 1.0
    norm = Normalize(0.0, top)
    cmap = colormaps["viridis"]
    for ax, (moment, snap, strain), (f, na) in zip(axes, panels, data):
        _particles(ax, f, np.hypot(*na.T), cmap, norm)
        size = float(np.median([np.sqrt(abs(_area(p))) for p in f["polys"]]))
        ax.quiver(f["centroid"][:, 0], f["centroid"][:, 1], na[:, 0], na[:, 1], angles="xy", scale_units="xy",
                  scale=top / (1.5 * size), width=0.003, color="w", edgecolor="k", linewidth=0.3)
        _frame_axes(ax, f["polys"])
        _panel_title(ax, moment, strain, "non-affine displacement")
        _legend(ax)
    fig.colorbar(ScalarMappable(norm, cmap), ax=axes, shrink=0.7, label="|non-affine displacement| (mm)")
    fig.suptitle(case_label(run) + ": displacement since the start of shear minus the boundary's affine field")
    return fig


def rotation_map(run):
    """shear_rotation: at the peak and at the end of shear, each particle filled by its rotation since the
    start of shear (degrees, counter-clockwise positive), on a diverging colour map symmetric about zero,
    one range for both pictures: ± rotation_range(run)."""
    fig, axes, panels = _two_panels(run)
    data = [load_fields(run, snap) for _, snap, _ in panels]
    top = rotation_range(data)
    norm = Normalize(-top, top)
    cmap = colormaps["RdBu_r"]
    for ax, (moment, snap, strain), f in zip(axes, panels, data):
        _particles(ax, f, np.degrees(f["rotation"]), cmap, norm)
        _frame_axes(ax, f["polys"])
        _panel_title(ax, moment, strain, "rotation")
        _legend(ax)
    fig.colorbar(ScalarMappable(norm, cmap), ax=axes, shrink=0.7, extend="both",
                 label="rotation since the start of shear (°, counter-clockwise +; ±{:g}th percentile)".format(
                     ROTATION_PERCENTILE))
    fig.suptitle(case_label(run) + ": particle rotation")
    return fig


def rotation_range(data):
    """The rotation map's half range (degrees): the ROTATION_PERCENTILE of |rotation| over the particles of
    every picture (1 when nothing rotates)."""
    rot = np.concatenate([np.degrees(np.abs(f["rotation"])) for f in data]) if data else np.zeros(0)
    top = float(np.percentile(rot, ROTATION_PERCENTILE)) if rot.size else 0.0
    return top if top > 0 else 1.0


def strain_map(run):
    """shear_strain: at the peak and at the end of shear, each particle filled by its local maximum shear
    strain (%, local_shear_strain), one range for both pictures (0 to the largest value)."""
    fig, axes, panels = _two_panels(run)
    data = []
    for _, snap, _ in panels:
        f = load_fields(run, snap)
        data.append((f, 100.0 * local_shear_strain(f)))
    top = max((float(np.nanmax(g)) for _, g in data if np.isfinite(g).any()), default=0.0) or 1.0
    norm = Normalize(0.0, top)
    cmap = colormaps["magma_r"]
    for ax, (moment, snap, strain), (f, g) in zip(axes, panels, data):
        _particles(ax, f, g, cmap, norm)
        _frame_axes(ax, f["polys"])
        _panel_title(ax, moment, strain, "local shear strain")
        _legend(ax)
    fig.colorbar(ScalarMappable(norm, cmap), ax=axes, shrink=0.7,
                 label="local maximum shear strain ε1 − ε2 (%)")
    fig.suptitle(case_label(run) + ": best-fit strain of each particle's neighbourhood since the start of shear")
    return fig
