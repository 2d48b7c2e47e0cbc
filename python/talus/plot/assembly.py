"""Pictures of the assembly from the VTK snapshots: the start, peak and end of shear, the final state of
other tests with the walls drawn, and shear.gif. Each picture function returns its Figure."""
import numpy as np
from matplotlib.animation import PillowWriter
from matplotlib.cm import ScalarMappable
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from .biaxial import case_label, peak_row, shear_rows
from .common import column, figure

MAX_GIF_FRAMES = 120
GIF_SIZE_IN, GIF_DPI = 8.0, 100  # 800 x 800 pixels
BOUNDARY_GREY = (0.6, 0.6, 0.6, 1.0)
WALL_COLOUR = "0.25"
# Width in points of the line of a frame's largest normal force; the others in proportion to theirs.
MAX_CHAIN_WIDTH = 3.0


def load_frame(snapshot):
    """A snapshot's particles (mm), generation, boundary flags, force-chain segments (mm), normal forces
    (N) and walls (see walls_of)."""
    part = snapshot.particles()
    polys = [1e3 * xy for xy in part.polygons()]
    n = len(polys)
    cd = part.cell_data
    frame = {"time_s": snapshot.time_s, "polys": polys,
             "generation": np.asarray(cd.get("generation", np.zeros(n))).astype(int),
             "boundary": np.asarray(cd.get("boundary", np.zeros(n))).astype(bool),
             "segments": np.zeros((0, 2, 2)), "force": np.zeros(0), "walls": [],
             "membrane": np.zeros((0, 2, 2))}
    cont = snapshot.contacts()
    if cont is not None:
        seg = cont.segments()
        kind = np.asarray(cont.cell_data.get("wall_contact", np.zeros(len(seg)))).astype(int)
        force = np.abs(np.asarray(cont.cell_data.get("normal_force_n", np.zeros(len(seg))), dtype=float))
        # wall_contact 2: a segment of the membrane, drawn as the outline rather than as a force chain.
        chain = kind != 2
        frame["segments"], frame["force"] = 1e3 * seg[chain], force[chain]
        frame["membrane"] = 1e3 * seg[~chain]
        walls = walls_of(1e3 * seg[kind == 1])
        # With a membrane the sides are not walls: its contacts would read as side walls.
        frame["walls"] = [w for w in walls if w[0] == "y"] if len(frame["membrane"]) else walls
    return frame


def walls_of(segments):
    """The walls the particles touch, from the particle-wall contacts (mm): each runs from a particle's
    centre to its contact point on a wall. Talus's walls are the four sides of a box, so the direction
    of the segment tells the side, and the median contact point its position. Returns a list of
    ('x' | 'y', position): a wall along x = position or along y = position. Walls no particle touches
    are not known from the snapshot and not returned."""
    if len(segments) == 0:
        return []
    d = segments[:, 1] - segments[:, 0]
    sides = {"left": [], "right": [], "bottom": [], "top": []}
    for (dx, dy), end in zip(d, segments[:, 1]):
        if abs(dx) >= abs(dy):
            sides["left" if dx < 0 else "right"].append(end[0])
        else:
            sides["bottom" if dy < 0 else "top"].append(end[1])
    return [("x" if side in ("left", "right") else "y", float(np.median(v)))
            for side, v in sides.items() if v]


def generation_colours(max_generation):
    """Discrete colours, one per generation 0..max_generation, with the norm that maps onto them."""
    import matplotlib.pyplot as plt

    n = max_generation + 1
    base = plt.get_cmap("tab10").colors if n <= 10 else plt.get_cmap("viridis")(np.linspace(0, 1, n))
    return ListedColormap(base[:n]), BoundaryNorm(np.arange(n + 1) - 0.5, n)


def _bounds(frames):
    pts = [np.concatenate(f["polys"]) for f in frames if f["polys"]]
    pts = np.concatenate(pts) if pts else np.zeros((1, 2))
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    for f in frames:  # the walls inside the picture too
        for axis, pos in f["walls"]:
            k = 0 if axis == "x" else 1
            lo[k], hi[k] = min(lo[k], pos), max(hi[k], pos)
    pad = 0.02 * max(hi - lo)
    return (lo[0] - pad, hi[0] + pad), (lo[1] - pad, hi[1] + pad)


class AssemblyView:
    """Axes that show one frame at a time: particles coloured by generation, force chains as lines whose
    width is the contact's normal force over the frame's largest, walls as thick grey lines."""

    def __init__(self, fig, ax, frames):
        self.ax = ax
        self.cmap, self.norm = generation_colours(max(int(f["generation"].max(initial=0)) for f in frames))
        self.polys = PolyCollection([], edgecolors="k", linewidths=0.25)
        self.chains = LineCollection([], colors="k", capstyle="round")
        self.walls = LineCollection([], colors=WALL_COLOUR, linewidths=3.0)
        self.membrane = LineCollection([], colors="tab:blue", linewidths=1.0)
        for c in (self.polys, self.chains, self.walls, self.membrane):
            ax.add_collection(c)
        self.xlim, self.ylim = _bounds(frames)
        ax.set_xlim(*self.xlim)
        ax.set_ylim(*self.ylim)
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        n = self.cmap.N
        bar = fig.colorbar(ScalarMappable(self.norm, self.cmap), ax=ax, shrink=0.75,
                           label="generation (0 = original)")
        bar.set_ticks(np.arange(n) if n <= 12 else np.linspace(0, n - 1, 6).round())
        handles = [Patch(color=BOUNDARY_GREY, label="boundary particles"),
                   Line2D([], [], color="k", lw=MAX_CHAIN_WIDTH,
                          label="normal force: width ∝ force, scaled to each picture's largest")]
        if any(f["walls"] for f in frames):
            handles.append(Line2D([], [], color=WALL_COLOUR, lw=3, label="walls (where particles touch them)"))
        if any(len(f["membrane"]) for f in frames):
            handles.append(Line2D([], [], color="tab:blue", lw=1, label="membrane"))
        # Below the axes, where it hides no particle.
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=2, fontsize=8,
                  frameon=False)

    def show(self, frame, title):
        colours = self.cmap(self.norm(frame["generation"]))
        colours[frame["boundary"]] = BOUNDARY_GREY
        self.polys.set_verts(frame["polys"])
        self.polys.set_facecolor(colours)
        largest = float(frame["force"].max(initial=0.0))
        self.chains.set_segments(frame["segments"])
        self.chains.set_linewidths(MAX_CHAIN_WIDTH * frame["force"] / largest if largest > 0 else 0.0)
        lines = [[(pos, self.ylim[0]), (pos, self.ylim[1])] if axis == "x" else
                 [(self.xlim[0], pos), (self.xlim[1], pos)] for axis, pos in frame["walls"]]
        self.walls.set_segments(lines)
        self.membrane.set_segments(frame["membrane"])
        self.ax.set_title("{}\nlargest normal force {:.3g} N".format(title, largest), fontsize=10)


def strain_at(h, t):
    """Axial strain (fraction) at time t (s), interpolated in the shear stage's history; NaN when t is
    outside the shear stage or unknown."""
    rows = shear_rows(h)
    ts, ea = column(h, "time_s")[rows], column(h, "axial_strain")[rows]
    ok = np.isfinite(ts) & np.isfinite(ea)
    if t is None or not ok.any() or t < ts[ok][0] or t > ts[ok][-1]:
        return np.nan
    return float(np.interp(t, ts[ok], ea[ok]))


def nearest_snapshot(times, t):
    """Index of the time nearest to t (the earlier one on a tie), or None."""
    times = np.asarray(times, dtype=float)
    if t is None or times.size == 0:
        return None
    return int(np.argmin(np.abs(times - t)))


def shear_moments(h):
    """Times (s) of the start of shear, the peak of sin φ and the end of shear; None where unknown."""
    t = column(h, "time_s")
    rows = np.flatnonzero(shear_rows(h) & np.isfinite(t))
    if rows.size == 0:
        return {"start": None, "peak": None, "end": None}
    k = peak_row(h)
    return {"start": float(t[rows[0]]), "peak": float(t[k]) if k is not None and np.isfinite(t[k]) else None,
            "end": float(t[rows[-1]])}


def chosen_snapshots(run):
    """{'start', 'peak', 'end'} -> (Snapshot or None, title text): the snapshots nearest each moment of
    the shear stage, each titled with its own strain; for the peak, the snapshot saved at the peak
    (vtk/particles_peak.vtp) when the run has one."""
    h = run.history
    snaps = [s for s in run.snapshots if s.particles_path]
    times = [s.time_s for s in snaps]
    out = {}
    names = {"start": "start of shear", "peak": "peak of sin φ", "end": "end of shear"}
    for moment, t in shear_moments(h).items():
        k = nearest_snapshot(times, t)
        if k is None:
            out[moment] = (None, "")
            continue
        ea = strain_at(h, snaps[k].time_s)
        what = "εa = {:.2f} %".format(100 * ea) if np.isfinite(ea) else "before the shear stage"
        title = "{}: snapshot at {}".format(names[moment], what)
        if moment == "peak":
            title += " (the peak is at εa = {:.2f} %)".format(100 * column(h, "axial_strain")[peak_row(h)])
        out[moment] = (snaps[k], title)
    peak = run.peak_snapshot
    k = peak_row(h)
    if peak is not None and k is not None:
        out["peak"] = (peak, "peak of sin φ: εa = {:.2f} %".format(100 * column(h, "axial_strain")[k]))
    return out


def picture(run, snapshot, title):
    """One snapshot of the assembly (by generation, force chains, walls) as a Figure."""
    frame = load_frame(snapshot)
    fig, ax = figure(figsize=(7, 7.6))
    AssemblyView(fig, ax, [frame]).show(frame, "{}\n{}".format(case_label(run), title))
    return fig


def final_picture(run):
    """assembly_final of a test without a shear stage: the last snapshot, or particles_final.csv."""
    snaps = [s for s in run.snapshots if s.particles_path]
    if snaps:
        return picture(run, snaps[-1], "final state (t = {:.4g} s)".format(snaps[-1].time_s))
    df = run.particles
    frame = {"time_s": None, "polys": [1e3 * v for v in df["vertices"]],
             "generation": df["generation"].to_numpy(dtype=int), "boundary": np.zeros(len(df), dtype=bool),
             "segments": np.zeros((0, 2, 2)), "force": np.zeros(0), "walls": []}
    fig, ax = figure(figsize=(7, 7.6))
    AssemblyView(fig, ax, [frame]).show(frame, "{}\nfinal state (particles_final.csv)".format(case_label(run)))
    return fig


def animation_frames(first, last, max_frames=MAX_GIF_FRAMES):
    """Evenly spaced indices from first to last (both kept), at most max_frames of them."""
    if first is None or last is None or last < first:
        return []
    n = min(last - first + 1, max_frames)
    return sorted(set(np.linspace(first, last, n).round().astype(int).tolist()))


def animation(run, path):
    """shear.gif: the shear stage from the snapshot nearest its start to the one nearest its end, each
    frame's forces scaled to its own largest. Returns the number of frames written (0: none)."""
    h = run.history
    snaps = [s for s in run.snapshots if s.particles_path]
    times = [s.time_s for s in snaps]
    m = shear_moments(h)
    indices = animation_frames(nearest_snapshot(times, m["start"]), nearest_snapshot(times, m["end"]))
    if not indices:
        return 0
    frames = [load_frame(snaps[i]) for i in indices]
    fig, ax = figure(figsize=(GIF_SIZE_IN, GIF_SIZE_IN))
    view = AssemblyView(fig, ax, frames)
    writer = PillowWriter(fps=10)
    with writer.saving(fig, path, dpi=GIF_DPI):
        for frame in frames:
            ea = strain_at(h, frame["time_s"])
            view.show(frame, "{}\nshear: εa = {:.2f} %".format(case_label(run), 100 * ea))
            writer.grab_frame()
    import matplotlib.pyplot as plt

    plt.close(fig)
    return len(frames)
