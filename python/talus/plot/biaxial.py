"""Curves of a biaxial test (a history with a "shear" stage). Each function takes a talus.Run and returns
its matplotlib Figure. Curves against axial strain cover the shear stage (strains are measured from its
start); the q-p path and the whole v-p path cover every stage."""
import numpy as np

from .common import column, figure, has_data, note

STAGE_COLOURS = {"compaction": "C0", "relaxation": "C1", "confining": "C2", "shear": "C3"}


def is_biaxial(run):
    h = run.history
    return h is not None and "stage" in h and bool((h["stage"] == "shear").any())


def shear_rows(h):
    return (h["stage"] == "shear").to_numpy()


def case_label(run):
    """'case, σ3 = 1 MPa': the confining pressure from summary.json, else estimated from the shear stage."""
    name = run.summary.get("case", "case")
    pc = run.summary.get("confining_pressure_pa")
    if isinstance(pc, (int, float)):
        return "{}, σ3 = {:.3g} MPa".format(name, pc / 1e6)
    h = run.history
    s3 = column(h, "sigma3_pa")[shear_rows(h)]
    if has_data(s3):
        return "{}, σ3 ≈ {:.3g} MPa".format(name, np.nanmedian(s3) / 1e6)
    return name


def peak_row(h):
    """Row index (into the whole history) of the largest sin φ in the shear stage, or None."""
    sin_phi = np.where(shear_rows(h), column(h, "sin_phi"), np.nan)
    if not has_data(sin_phi):
        return None
    return int(np.nanargmax(sin_phi))


def _shear(run):
    h = run.history
    rows = shear_rows(h)
    return h, rows, 100.0 * column(h, "axial_strain")[rows]


def _panel_sin_phi(ax, h, rows, ea):
    ax.plot(ea, column(h, "sin_phi")[rows], color="C1", label="sin φ")
    k = peak_row(h)
    if k is not None:
        s = column(h, "sin_phi")[k]
        phi = np.degrees(np.arcsin(np.clip(s, -1, 1)))
        # In the legend, where it cannot overprint a tick label or the curve.
        ax.plot(100 * column(h, "axial_strain")[k], s, "o", color="C3", zorder=3,
                label="φmax = {:.1f}° at εa = {:.2f} %".format(phi, 100 * column(h, "axial_strain")[k]))
        ax.axhline(s, color="C3", lw=0.8, ls="--")
        ax.legend(loc="lower right", fontsize=8)
    ax.set_ylabel("sin φ = (σ1 − σ3)/(σ1 + σ3) (-)")
    ax.set_title("mobilised friction")


def _panel_breakage(ax, h, rows, ea):
    bp, bg = column(h, "breakage_percent")[rows], column(h, "marsal_bg")[rows]
    if not has_data(bp) and not has_data(bg):
        note(ax, "breakage off (no breakage data)")
    if has_data(bp):
        ax.plot(ea, bp, color="C4", label="broken originals (%)")
    if has_data(bg):
        ax.plot(ea, bg, color="C5", label="Marsal Bg (%)")
    if has_data(bp) or has_data(bg):
        ax.legend(fontsize=8)
    ax.set_ylabel("breakage (%)")
    ax.set_title("breakage")


def response(run):
    """biaxial_stress_strain: q, sin φ, volumetric strain and breakage against axial strain (shear)."""
    h, rows, ea = _shear(run)
    fig, axes = figure(2, 2, figsize=(11, 8), sharex=True)
    aq, af, av, ab = axes.flat
    aq.plot(ea, column(h, "q_pa")[rows] / 1e6, color="C0")
    aq.set_ylabel("deviatoric stress q = σ1 − σ3 (MPa)")
    aq.set_title("deviatoric stress")
    _panel_sin_phi(af, h, rows, ea)
    av.plot(ea, 100 * column(h, "volumetric_strain")[rows], color="C2")
    av.axhline(0, color="0.5", lw=0.6)
    av.set_ylabel("volumetric strain (%, dilation +)")
    av.set_title("volume change")
    _panel_breakage(ab, h, rows, ea)
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("axial strain (%)")
    fig.suptitle("{}: shear stage".format(case_label(run)))
    return fig


def stress_ratio(run):
    """biaxial_stress_ratio: σ1/σ3 against axial strain (shear), its maximum marked."""
    h, rows, ea = _shear(run)
    s1, s3 = column(h, "sigma1_pa")[rows], column(h, "sigma3_pa")[rows]
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(s3 > 0, s1 / s3, np.nan)
    fig, ax = figure(figsize=(7, 4.5))
    ax.plot(ea, ratio, color="C0", label="σ1/σ3")
    if has_data(ratio):
        k = int(np.nanargmax(ratio))
        ax.plot(ea[k], ratio[k], "o", color="C3",
                label="(σ1/σ3)max = {:.2f} at εa = {:.2f} %".format(ratio[k], ea[k]))
    ax.set_xlabel("axial strain (%)")
    ax.set_ylabel("principal stress ratio σ1/σ3 (-)")
    ax.set_title("{}: stress ratio, shear stage".format(case_label(run)))
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    return fig


def volumetric_breakage(run):
    """biaxial_volumetric_breakage: volumetric strain against the broken share of the originals."""
    h, rows, _ = _shear(run)
    bp = column(h, "breakage_percent")[rows]
    fig, ax = figure(figsize=(7, 4.5))
    if has_data(bp):
        ax.plot(bp, 100 * column(h, "volumetric_strain")[rows], "-o", ms=2.5, color="C2")
    else:
        note(ax, "breakage off (no breakage data)")
    ax.set_xlabel("broken original particles (%)")
    ax.set_ylabel("volumetric strain (%, dilation +)")
    ax.set_title("{}: volumetric strain vs breakage, shear stage".format(case_label(run)))
    ax.grid(True, alpha=0.3)
    return fig


def _stage_runs(stage):
    """(stage name, row slice) of each run of equal stages; each slice starts at the last row of the one
    before, so that the drawn path has no gaps."""
    starts = np.flatnonzero(np.concatenate(([True], stage[1:] != stage[:-1])))
    ends = np.append(starts[1:], len(stage))
    return [(stage[a], slice(max(a - 1, 0), b)) for a, b in zip(starts, ends)]


def paths(run):
    """biaxial_paths: the q-p path of every stage; the v-p path of the shear stage on axes fitted to it;
    and the whole v-p path (loose placement included) on its own axes."""
    h = run.history
    p, q, v = column(h, "p_pa") / 1e6, column(h, "q_pa") / 1e6, column(h, "specific_volume")
    stage = h["stage"].to_numpy(dtype=str)
    fig, (aq, avs, ava) = figure(1, 3, figsize=(15, 4.8))
    labelled = set()
    for name, rows in _stage_runs(stage):
        style = {"color": STAGE_COLOURS.get(name), "label": None if name in labelled else name}
        labelled.add(name)
        aq.plot(p[rows], q[rows], "-", **style)
        ava.plot(p[rows], v[rows], "-", **style)
    rows = shear_rows(h)
    avs.plot(p[rows], v[rows], "-", color=STAGE_COLOURS["shear"], label="shear")
    k = peak_row(h)
    if k is not None:
        for ax in (aq, avs, ava):
            ax.plot(p[k], (q if ax is aq else v)[k], "*", ms=11, color="k", label="peak sin φ")
    aq.set_ylabel("deviatoric stress q (MPa)")
    for ax in (avs, ava):
        ax.set_ylabel("specific volume v = 1 + e (-)")
    for ax in (aq, avs, ava):
        ax.set_xlabel("mean stress p = (σ1 + 2σ3)/3 (MPa)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    aq.set_title("q–p path, every stage")
    avs.set_title("v–p path, shear stage")
    ava.set_title("v–p path, every stage")
    fig.suptitle(case_label(run))
    return fig


def grading(run):
    """grading: the grading curves before and after (percent passing against sieve size, log axis)."""
    from matplotlib.ticker import FormatStrFormatter

    fig, ax = figure(figsize=(7, 4.5))
    for name, df, colour in (("before", run.psd_initial, "C0"), ("after", run.psd_final, "C3")):
        if df is None:
            continue
        size, passing = column(df, "sieve_size_m"), column(df, "percent_passing")
        ok = size > 0  # a log axis cannot show a zero sieve (the pan)
        ax.semilogx(1e3 * size[ok], passing[ok], "-o", ms=3, color=colour, label=name)
    ax.xaxis.set_major_formatter(FormatStrFormatter("%g"))  # 0.5, 1, 10 rather than 10^0
    ax.set_xlabel("sieve size (mm)")
    ax.set_ylabel("percent passing (%)")
    ax.set_ylim(0, 100)
    ax.set_title("{}: grading before and after".format(case_label(run)))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return fig
