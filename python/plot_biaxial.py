"""Figures of a biaxial test (a history with a "shear" stage), drawn by plot_case.py into FOLDER/figures/.

Curves against axial strain cover the shear stage only (strains are measured from its start); the q-p and
v-p paths cover all stages. The assembly pictures and the animation are drawn from the VTK snapshots in
vtk/, each moment shown by the snapshot nearest to it in time.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.animation import PillowWriter  # noqa: E402
from matplotlib.cm import ScalarMappable  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402
from matplotlib.colors import BoundaryNorm, ListedColormap  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.ticker import FormatStrFormatter  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import talus_results as tr  # noqa: E402
from talus_results import column, has_data  # noqa: E402

MAX_GIF_FRAMES = 60
STAGE_COLOURS = {"compaction": "C0", "relaxation": "C1", "confining": "C2", "shear": "C3"}
BOUNDARY_GREY = (0.6, 0.6, 0.6, 1.0)
# Width in points of the line of the largest force drawn; the others are proportional to their force.
MAX_CHAIN_WIDTH = 3.0


def is_biaxial(h):
    return "stage" in h and bool(np.any(h["stage"] == "shear"))


def shear_rows(h):
    return h["stage"] == "shear"


def case_label(h, summary):
    """'case, σ3 = 1 MPa': the confining pressure from summary.json, else estimated from the shear stage."""
    name = summary.get("case", "case")
    pc = summary.get("confining_pressure_pa")
    if isinstance(pc, (int, float)):
        return "{}, σ3 = {:.3g} MPa".format(name, pc / 1e6)
    s3 = column(h, "sigma3_pa")[shear_rows(h)]
    if has_data(s3):
        return "{}, σ3 ≈ {:.3g} MPa".format(name, np.nanmedian(s3) / 1e6)
    return name


def peak_row(h):
    """Index (into the whole history) of the largest sin φ in the shear stage, or None without one."""
    sin_phi = np.where(shear_rows(h), column(h, "sin_phi"), np.nan)
    if not has_data(sin_phi):
        return None
    return int(np.nanargmax(sin_phi))


def moments(h):
    """Times (s) of the start of shear, the peak of sin φ and the end of shear; None where unknown."""
    t = column(h, "time_s")
    rows = np.flatnonzero(shear_rows(h) & np.isfinite(t))
    if rows.size == 0:
        return {"start": None, "peak": None, "end": None}
    k = peak_row(h)
    return {"start": float(t[rows[0]]), "peak": float(t[k]) if k is not None and np.isfinite(t[k]) else None,
            "end": float(t[rows[-1]])}


def nearest_snapshot(snapshot_times, t):
    """Index of the snapshot whose time is nearest to t (the earlier one on a tie), or None."""
    times = np.asarray(snapshot_times, dtype=float)
    if t is None or times.size == 0:
        return None
    return int(np.argmin(np.abs(times - t)))


def select_snapshots(series, h):
    """Series index of the snapshot shown for each moment: {'start': i, 'peak': j, 'end': k}."""
    times = [s["time"] for s in series if s["particles"]]
    usable = [i for i, s in enumerate(series) if s["particles"]]
    out = {}
    for name, t in moments(h).items():
        k = nearest_snapshot(times, t)
        out[name] = usable[k] if k is not None else None
    return out


def animation_frames(first, last, max_frames=MAX_GIF_FRAMES):
    """Evenly spaced series indices from first to last (both kept), at most max_frames of them."""
    if first is None or last is None or last < first:
        return []
    n = min(last - first + 1, max_frames)
    return sorted(set(np.linspace(first, last, n).round().astype(int).tolist()))


def strain_at(h, t):
    """Axial strain (fraction) in the shear stage at time t, interpolated in the history."""
    rows = shear_rows(h)
    ts, ea = column(h, "time_s")[rows], column(h, "axial_strain")[rows]
    ok = np.isfinite(ts) & np.isfinite(ea)
    if not ok.any():
        return np.nan
    return float(np.interp(t, ts[ok], ea[ok]))


def _save(fig, out, name):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=130)
    plt.close(fig)


def _note(ax, text):
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", color="0.4")


def _panel_q(ax, h, rows):
    ax.plot(100 * h["axial_strain"][rows], column(h, "q_pa")[rows] / 1e6, color="C0")
    ax.set_ylabel("deviatoric stress q = σ1 − σ3 (MPa)")
    ax.set_title("deviatoric stress")


def _panel_sin_phi(ax, h, rows):
    ea = 100 * h["axial_strain"]
    ax.plot(ea[rows], column(h, "sin_phi")[rows], color="C1")
    k = peak_row(h)
    if k is not None:
        s = h["sin_phi"][k]
        phi = np.degrees(np.arcsin(np.clip(s, -1, 1)))
        ax.plot(ea[k], s, "o", color="C3", zorder=3)
        ax.axhline(s, color="C3", lw=0.8, ls="--")
        ax.annotate("φmax = {:.1f}° at εa = {:.2f} %".format(phi, ea[k]), (ea[k], s),
                    xytext=(0, -18), textcoords="offset points", ha="center", color="C3")
    ax.set_ylabel("sin φ = (σ1 − σ3)/(σ1 + σ3) (-)")
    ax.set_title("mobilised friction")


def _panel_volumetric(ax, h, rows):
    ax.plot(100 * h["axial_strain"][rows], 100 * column(h, "volumetric_strain")[rows], color="C2")
    ax.axhline(0, color="0.5", lw=0.6)
    ax.set_ylabel("volumetric strain (%, dilation +)")
    ax.set_title("volume change")


def _panel_breakage(ax, h, rows):
    ea = 100 * h["axial_strain"][rows]
    bp, bg = column(h, "breakage_percent")[rows], column(h, "marsal_bg")[rows]
    if not has_data(bp) and not has_data(bg):
        _note(ax, "breakage off (no breakage data)")
    if has_data(bp):
        ax.plot(ea, bp, color="C4", label="broken originals (%)")
    if has_data(bg):
        ax.plot(ea, bg, color="C5", label="Marsal Bg (%)")
    if has_data(bp) or has_data(bg):
        ax.legend()
    ax.set_ylabel("breakage (%)")
    ax.set_title("breakage")


def plot_response(h, label, out, fmt):
    """q, sin φ, volumetric strain and breakage against axial strain in the shear stage, one panel each."""
    rows = shear_rows(h)
    fig, axes = plt.subplots(2, 2, figsize=(11, 8), sharex=True)
    for ax, panel in zip(axes.flat, (_panel_q, _panel_sin_phi, _panel_volumetric, _panel_breakage)):
        panel(ax, h, rows)
        ax.grid(True, alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("axial strain (%)")
    fig.suptitle("{}: shear stage".format(label))
    _save(fig, out, "biaxial_stress_strain." + fmt)


def plot_volumetric_breakage(h, label, out, fmt):
    rows = shear_rows(h)
    bp = column(h, "breakage_percent")[rows]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    if has_data(bp):
        ax.plot(bp, 100 * column(h, "volumetric_strain")[rows], "-o", ms=2.5, color="C2")
    else:
        _note(ax, "breakage off (no breakage data)")
    ax.set_xlabel("broken original particles (%)")
    ax.set_ylabel("volumetric strain (%, dilation +)")
    ax.set_title("{}: volumetric strain vs breakage, shear stage".format(label))
    ax.grid(True, alpha=0.3)
    _save(fig, out, "biaxial_volumetric_breakage." + fmt)


def plot_paths(h, label, out, fmt):
    """q-p and v-p paths over all stages, each stage in its own colour, the peak of sin φ marked."""
    p, q, v = column(h, "p_pa") / 1e6, column(h, "q_pa") / 1e6, column(h, "specific_volume")
    fig, (aq, av) = plt.subplots(1, 2, figsize=(11, 4.5))
    stage = h["stage"]
    starts = np.flatnonzero(np.concatenate(([True], stage[1:] != stage[:-1])))
    labelled = set()
    for a, b in zip(starts, np.append(starts[1:], len(stage))):
        # Each stage starts from the last row of the one before, so the path has no gaps.
        rows = slice(max(a - 1, 0), b)
        style = {"color": STAGE_COLOURS.get(stage[a]), "label": None if stage[a] in labelled else stage[a]}
        labelled.add(stage[a])
        aq.plot(p[rows], q[rows], "-", **style)
        av.plot(p[rows], v[rows], "-", **style)
    k = peak_row(h)
    if k is not None:
        aq.plot(p[k], q[k], "*", ms=11, color="k", label="peak sin φ")
        av.plot(p[k], v[k], "*", ms=11, color="k", label="peak sin φ")
    aq.set_ylabel("deviatoric stress q (MPa)")
    av.set_ylabel("specific volume v = 1 + e (-)")
    for ax in (aq, av):
        ax.set_xlabel("mean stress p = (σ1 + 2σ3)/3 (MPa)")
        ax.grid(True, alpha=0.3)
        ax.legend()
    aq.set_title("q–p path, all stages")
    av.set_title("v–p path, all stages")
    fig.suptitle(label)
    _save(fig, out, "biaxial_paths." + fmt)


def plot_grading(folder, label, out, fmt):
    curves = [("before", tr.read_psd(folder, "psd_initial.csv"), "C0"),
              ("after", tr.read_psd(folder, "psd_final.csv"), "C3")]
    if all(c is None for _, c, _ in curves):
        return
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, curve, colour in curves:
        if curve is not None:
            size, passing = curve
            ok = size > 0  # a log axis cannot show a zero sieve (the pan)
            ax.semilogx(1e3 * size[ok], passing[ok], "-o", ms=3, color=colour, label=name)
    ax.xaxis.set_major_formatter(FormatStrFormatter("%g"))  # 0.5, 1, 10 rather than 10^0
    ax.set_xlabel("sieve size (mm)")
    ax.set_ylabel("percent passing (%)")
    ax.set_ylim(0, 100)
    ax.set_title("{}: grading before and after".format(label))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    _save(fig, out, "grading." + fmt)


def load_snapshot(entry):
    """Particles (mm), generation, boundary flags, force-chain segments (mm) and forces of a snapshot."""
    part = tr.read_vtp(entry["particles"])
    polys = [1e3 * xy for xy in tr.vtp_polygons(part)]
    n = len(polys)
    cd = part["cell_data"]
    frame = {"time": entry["time"], "polys": polys,
             "generation": cd.get("generation", np.zeros(n)).astype(int),
             "boundary": cd.get("boundary", np.zeros(n)).astype(bool),
             "segments": np.zeros((0, 2, 2)), "force": np.zeros(0), "membrane": np.zeros((0, 2, 2))}
    if entry["contacts"] and os.path.exists(entry["contacts"]):
        cont = tr.read_vtp(entry["contacts"])
        segments = 1e3 * tr.vtp_segments(cont)
        force = np.abs(cont["cell_data"].get("normal_force_n", np.zeros(len(segments))))
        # wall_contact 2: a segment of the membrane, drawn as the outline rather than as a force chain.
        on_membrane = cont["cell_data"].get("wall_contact", np.zeros(len(segments))) == 2
        frame["segments"], frame["force"] = segments[~on_membrane], force[~on_membrane]
        frame["membrane"] = segments[on_membrane]
    return frame


def generation_colours(max_generation):
    """Discrete colours, one per generation 0..max_generation, with the norm that maps onto them."""
    n = max_generation + 1
    base = plt.get_cmap("tab10").colors if n <= 10 else plt.get_cmap("viridis")(np.linspace(0, 1, n))
    cmap = ListedColormap(base[:n])
    return cmap, BoundaryNorm(np.arange(n + 1) - 0.5, n)


def _bounds(frames):
    pts = np.concatenate([np.concatenate(f["polys"]) for f in frames if f["polys"]] or [np.zeros((1, 2))])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.02 * max(hi - lo)
    return (lo[0] - pad, hi[0] + pad), (lo[1] - pad, hi[1] + pad)


class AssemblyView:
    """Axes showing one snapshot at a time: particles by generation, force chains by width."""

    def __init__(self, fig, ax, frames):
        self.ax = ax
        self.cmap, self.norm = generation_colours(max(int(f["generation"].max(initial=0)) for f in frames))
        self.force_ref = max([f["force"].max(initial=0.0) for f in frames] + [0.0])
        self.polys = PolyCollection([], edgecolors="k", linewidths=0.25)
        self.chains = LineCollection([], colors="k", capstyle="round")
        self.membrane = LineCollection([], colors="tab:blue", linewidths=1.0)
        ax.add_collection(self.polys)
        ax.add_collection(self.chains)
        ax.add_collection(self.membrane)
        xlim, ylim = _bounds(frames)
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        self._keys(fig)

    def _keys(self, fig):
        n = self.cmap.N
        bar = fig.colorbar(ScalarMappable(self.norm, self.cmap), ax=self.ax, shrink=0.75,
                           label="generation (0 = original)")
        bar.set_ticks(np.arange(n) if n <= 12 else np.linspace(0, n - 1, 6).round())
        chain = Line2D([], [], color="k", lw=MAX_CHAIN_WIDTH,
                       label="largest normal force {:.3g} N".format(self.force_ref))
        # Below the axes, where it hides no particle.
        self.ax.legend(handles=[Patch(color=BOUNDARY_GREY, label="boundary particles"), chain],
                       loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8, frameon=False)

    def show(self, frame, title):
        colours = self.cmap(self.norm(frame["generation"]))
        colours[frame["boundary"]] = BOUNDARY_GREY
        self.polys.set_verts(frame["polys"])
        self.polys.set_facecolor(colours)
        scale = MAX_CHAIN_WIDTH / self.force_ref if self.force_ref > 0 else 0.0
        self.chains.set_segments(frame["segments"])
        self.chains.set_linewidths(scale * frame["force"])
        self.membrane.set_segments(frame["membrane"])
        self.ax.set_title(title, fontsize=10)


def _frame_title(h, label, frame, moment=""):
    ea = strain_at(h, frame["time"])
    return "{}\n{}εa = {:.2f} %  (t = {:.4g} s)".format(label, moment, 100 * ea, frame["time"])


def plot_assembly_pictures(h, series, label, out, fmt, cache):
    chosen = select_snapshots(series, h)
    names = {"start": "start of shear", "peak": "peak of sin φ", "end": "end of shear"}
    for moment, index in chosen.items():
        if index is None:
            continue
        frame = cache(index)
        fig, ax = plt.subplots(figsize=(7, 7))
        AssemblyView(fig, ax, [frame]).show(frame, _frame_title(h, label, frame, names[moment] + ": "))
        _save(fig, out, "assembly_{}.{}".format(moment, fmt))


def plot_animation(h, series, label, out, cache):
    """shear.gif: the shear stage from the snapshot nearest its start to the one nearest its end."""
    chosen = select_snapshots(series, h)
    indices = animation_frames(chosen["start"], chosen["end"])
    if not indices:
        return
    frames = [cache(i) for i in indices]
    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    view = AssemblyView(fig, ax, frames)
    fig.tight_layout()
    writer = PillowWriter(fps=8)
    with writer.saving(fig, os.path.join(out, "shear.gif"), dpi=80):
        for frame in frames:
            view.show(frame, _frame_title(h, label, frame, "shear: "))
            writer.grab_frame()
    plt.close(fig)


def plot_snapshots(folder, h, label, out, fmt):
    series = tr.read_series(folder)
    if not series:
        print("talus plot: no vtk/series.pvd; assembly pictures and shear.gif skipped", file=sys.stderr)
        return
    loaded = {}

    def cache(index):
        if index not in loaded:
            loaded[index] = load_snapshot(series[index])
        return loaded[index]

    plot_assembly_pictures(h, series, label, out, fmt, cache)
    plot_animation(h, series, label, out, cache)


def plot_all(folder, h, summary, out, fmt):
    """Every biaxial figure of the result folder into out/."""
    label = case_label(h, summary)
    if not has_data(column(h, "axial_strain")[shear_rows(h)]):
        print("talus plot: no axial strain in the shear stage; strain curves skipped", file=sys.stderr)
    else:
        plot_response(h, label, out, fmt)
        plot_volumetric_breakage(h, label, out, fmt)
    plot_paths(h, label, out, fmt)
    plot_grading(folder, label, out, fmt)
    plot_snapshots(folder, h, label, out, fmt)
