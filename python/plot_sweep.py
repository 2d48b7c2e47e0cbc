"""Study figures of a `talus sweep` folder (it holds sweep.csv), all cases overlaid, into FOLDER/figures/.

    /usr/bin/python3 python/plot_sweep.py out/paper_study [--format png|svg]

A colour per confining pressure and a line style per group, a group being the cases that share every
swept value but the confining pressure (with breakage, without breakage, a rock, a Rat_F). Figures:
  sweep_curves       q, sin φ, volumetric strain and Marsal Bg against axial strain (shear stage)
  sweep_paths        q–p and v–p paths of the shear stage
  sweep_phi_max      φmax against confining pressure, per group
  sweep_breakage     breakage percentage and Bg against confining pressure, per group
  sweep_bg_ratio     Bg against (σ1/σ3)max
  sweep_at_<P>       the curves of every group at a pressure where groups of one pressure each were run
                     (the rock and Rat_F studies)
What the sweep does not vary, or has no data for, is skipped. Only completed cases are drawn.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import talus_results as tr  # noqa: E402
from talus_results import column, has_data  # noqa: E402

PRESSURE_KEY = "test.confining_pressure"
BREAKAGE_KEY = "breakage.enabled"
FIGURE_COLUMNS = ("phi_max_deg", "q_max_pa", "breakage_percent_final", "marsal_bg_final", "n_break_events",
                  "wall_time_s")
LINE_STYLES = ["-", "--", ":", "-.", (0, (5, 1, 1, 1)), (0, (1, 3)), (0, (8, 2)), (0, (3, 1, 1, 1, 1, 1))]
MARKERS = ["o", "s", "^", "v", "D", "P", "X", "*"]
# Keys whose values are stresses or moduli in Pa, shown in MPa or GPa in labels.
PASCAL_KEYS = ("test.confining_pressure", "rock.sigma_c", "rock.E", "test.compaction_stress")


def read_sweep(folder):
    """The cases of sweep.csv in order: name, status, swept values (text) and, when completed, the
    case's summary.json and history.csv."""
    with open(os.path.join(folder, "sweep.csv"), newline="") as f:
        reader = csv.DictReader(f)
        keys = [k for k in reader.fieldnames if k not in ("case", "status") and k not in FIGURE_COLUMNS]
        rows = list(reader)
    cases = []
    for r in rows:
        case = {"name": r["case"], "status": r["status"], "values": {k: r.get(k, "") for k in keys},
                "summary": {}, "history": {}}
        path = os.path.join(folder, r["case"])
        if r["status"] == "completed" and os.path.exists(os.path.join(path, "history.csv")):
            case["summary"] = tr.read_summary(path)
            case["history"] = tr.read_history(path)
        cases.append(case)
    return keys, cases


def pressure_of(case):
    """σ3 in Pa: summary.json, else the swept value (sweep.csv holds SI values); None if unknown."""
    p = case["summary"].get("confining_pressure_pa")
    if isinstance(p, (int, float)):
        return float(p)
    try:
        return float(case["values"].get(PRESSURE_KEY, ""))
    except ValueError:
        return None


def pretty(key, text):
    if key == BREAKAGE_KEY:
        return "with breakage" if text == "true" else "without breakage"
    leaf = key.rsplit(".", 1)[-1]
    try:
        v = float(text)
    except ValueError:
        return "{} {}".format(leaf, text)
    if key in PASCAL_KEYS:
        return "{} {:g} {}".format(leaf, v / 1e9 if v >= 1e9 else v / 1e6, "GPa" if v >= 1e9 else "MPa")
    return "{} {:g}".format(leaf, v)


def make_groups(keys, cases):
    """Cases sharing every swept value but σ3, in order of first appearance, each with a label naming
    what sets it apart: whether breakage is on, and the values that differ from the most common ones."""
    others = [k for k in keys if k != PRESSURE_KEY]
    common = {}
    for k in others:
        values = [c["values"][k] for c in cases]
        common[k] = max(set(values), key=values.count)
    groups = {}
    for c in cases:
        groups.setdefault(tuple(c["values"][k] for k in others), []).append(c)
    out = []
    for key, members in groups.items():
        values = dict(zip(others, key))
        parts = [pretty(k, v) for k, v in values.items() if k == BREAKAGE_KEY or v != common[k]]
        k = len(out)
        out.append({"label": ", ".join(parts) or "cases", "cases": members,
                    "style": LINE_STYLES[k % len(LINE_STYLES)], "marker": MARKERS[k % len(MARKERS)]})
    return out


def pressure_colours(cases):
    pressures = sorted({p for p in (pressure_of(c) for c in cases) if p is not None})
    cmap = plt.get_cmap("viridis")
    n = len(pressures)
    return {p: cmap(0.85 * k / max(n - 1, 1)) for k, p in enumerate(pressures)}


def mpa(p):
    return "σ3 = {:g} MPa".format(p / 1e6) if p is not None else "σ3 unknown"


def _save(fig, out, name):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=130)
    plt.close(fig)


def legend_keys(ax, groups, colours, where="best"):
    """One legend: a colour per pressure drawn, a line style per group."""
    shown = {pressure_of(c) for g in groups for c in g["cases"]}
    handles = [Line2D([], [], color=c, lw=2, label=mpa(p)) for p, c in colours.items() if p in shown]
    handles += [Line2D([], [], color="k", ls=g["style"], marker=g["marker"], ms=4, label=g["label"])
                for g in groups]
    ax.legend(handles=handles, fontsize=7, loc=where)


def shear(h):
    return h["stage"] == "shear" if "stage" in h else np.zeros(0, dtype=bool)


def has_shear(case):
    h = case["history"]
    return bool(h) and bool(np.any(shear(h))) and has_data(column(h, "axial_strain")[shear(h)])


CURVES = (("q_pa", 1e-6, "deviatoric stress q = σ1 − σ3 (MPa)"),
          ("sin_phi", 1.0, "sin φ = (σ1 − σ3)/(σ1 + σ3) (-)"),
          ("volumetric_strain", 100.0, "volumetric strain (%, dilation +)"),
          ("marsal_bg", 1.0, "Marsal Bg (%)"))


def plot_curves(groups, colours, out, name, title, fmt):
    """q, sin φ, εv and Bg against εa in the shear stage, every case of `groups` overlaid."""
    drawn = [g for g in groups if any(has_shear(c) for c in g["cases"])]
    if not drawn:
        return False
    fig, axes = plt.subplots(2, 2, figsize=(12, 9), sharex=True)
    for ax, (col, scale, ylabel) in zip(axes.flat, CURVES):
        for g in drawn:
            for c in (c for c in g["cases"] if has_shear(c)):
                h, rows = c["history"], shear(c["history"])
                ax.plot(100 * h["axial_strain"][rows], scale * column(h, col)[rows], ls=g["style"],
                        color=colours.get(pressure_of(c), "k"), lw=1.2)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("axial strain (%)")
    legend_keys(axes[0][0], drawn, colours)
    fig.suptitle(title)
    _save(fig, out, "{}.{}".format(name, fmt))
    return True


def plot_paths(groups, colours, out, fmt):
    drawn = [g for g in groups if any(has_shear(c) for c in g["cases"])]
    if not drawn:
        return
    fig, (aq, av) = plt.subplots(1, 2, figsize=(12, 5))
    for g in drawn:
        for c in (c for c in g["cases"] if has_shear(c)):
            h, rows = c["history"], shear(c["history"])
            colour = colours.get(pressure_of(c), "k")
            p = column(h, "p_pa")[rows] / 1e6
            aq.plot(p, column(h, "q_pa")[rows] / 1e6, ls=g["style"], color=colour, lw=1.2)
            av.plot(p, column(h, "specific_volume")[rows], ls=g["style"], color=colour, lw=1.2)
    aq.set_ylabel("deviatoric stress q (MPa)")
    av.set_ylabel("specific volume v = 1 + e (-)")
    for ax in (aq, av):
        ax.set_xlabel("mean stress p = (σ1 + 2σ3)/3 (MPa)")
        ax.grid(True, alpha=0.3)
    aq.set_title("q–p paths, shear stage")
    av.set_title("v–p paths, shear stage")
    legend_keys(aq, drawn, colours)
    _save(fig, out, "sweep_paths." + fmt)


def figure_of(case, name):
    v = case["summary"].get(name)
    return float(v) if isinstance(v, (int, float)) else np.nan


def ratio_max(case):
    """(σ1/σ3)max over the shear stage."""
    if not has_shear(case):
        return np.nan
    h, rows = case["history"], shear(case["history"])
    s1, s3 = column(h, "sigma1_pa")[rows], column(h, "sigma3_pa")[rows]
    ok = np.isfinite(s1) & np.isfinite(s3) & (s3 > 0)
    return float(np.max(s1[ok] / s3[ok])) if ok.any() else np.nan


def against_pressure(ax, groups, value):
    """`value(case)` against σ3 (MPa), one line per group (a marker alone for a group of one pressure)."""
    for g in groups:
        pts = sorted((pressure_of(c) / 1e6, value(c)) for c in g["cases"] if pressure_of(c) is not None)
        pts = [(x, y) for x, y in pts if np.isfinite(y)]
        if pts:
            x, y = zip(*pts)
            ax.plot(x, y, ls=g["style"] if len(pts) > 1 else "none", marker=g["marker"], color="k",
                    label=g["label"])
    ax.set_xlabel("confining pressure σ3 (MPa)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)


def breakage_ran(cases):
    return any(c["values"].get(BREAKAGE_KEY) == "true" or figure_of(c, "n_break_events") > 0 for c in cases)


def plot_versus_pressure(groups, cases, out, fmt):
    if len({pressure_of(c) for c in cases if c["summary"]} - {None}) < 2:
        return
    fig, ax = plt.subplots(figsize=(7, 5))
    against_pressure(ax, groups, lambda c: figure_of(c, "phi_max_deg"))
    ax.set_ylabel("peak friction angle φmax (°)")
    ax.set_title("φmax against confining pressure")
    _save(fig, out, "sweep_phi_max." + fmt)
    if not breakage_ran(cases):
        return
    fig, (ab, ag) = plt.subplots(1, 2, figsize=(12, 5))
    against_pressure(ab, groups, lambda c: figure_of(c, "breakage_percent_final"))
    ab.set_ylabel("broken original particles at the end (%)")
    against_pressure(ag, groups, lambda c: figure_of(c, "marsal_bg_final"))
    ag.set_ylabel("Marsal Bg at the end (%)")
    fig.suptitle("breakage against confining pressure")
    _save(fig, out, "sweep_breakage." + fmt)


def plot_bg_ratio(groups, colours, cases, out, fmt):
    if not breakage_ran(cases):
        return
    fig, ax = plt.subplots(figsize=(7, 5))
    for g in groups:
        for c in g["cases"]:
            x, y = ratio_max(c), figure_of(c, "marsal_bg_final")
            if np.isfinite(x) and np.isfinite(y):
                ax.plot(x, y, ls="none", marker=g["marker"], color=colours.get(pressure_of(c), "k"))
    ax.set_xlabel("(σ1/σ3)max (-)")
    ax.set_ylabel("Marsal Bg at the end (%)")
    ax.set_title("Marsal breakage factor against peak stress ratio")
    ax.grid(True, alpha=0.3)
    handles = [Line2D([], [], ls="none", marker="o", color=c, label=mpa(p)) for p, c in colours.items()]
    handles += [Line2D([], [], ls="none", marker=g["marker"], color="k", label=g["label"]) for g in groups]
    ax.legend(handles=handles, fontsize=7)
    _save(fig, out, "sweep_bg_ratio." + fmt)


def series_and_studies(groups):
    """Groups run at several pressures (the series), and per pressure the groups run only there (a study
    at one pressure) together with the series' case at that pressure, for reference."""
    series = [g for g in groups if len({pressure_of(c) for c in g["cases"]}) > 1]
    if not series:
        return groups, {}  # one pressure: the curves of every case are the study
    studies = {}
    for g in groups:
        if g in series:
            continue
        for c in g["cases"]:
            studies.setdefault(pressure_of(c), [])
        studies[pressure_of(g["cases"][0])].append(g)
    for p, own in studies.items():
        reference = [dict(s, cases=[c for c in s["cases"] if pressure_of(c) == p]) for s in series]
        studies[p] = [r for r in reference if r["cases"]] + own
    return series, studies


def plot_all(folder, fmt):
    keys, cases = read_sweep(folder)
    out = os.path.join(folder, "figures")
    os.makedirs(out, exist_ok=True)
    skipped = [c["name"] for c in cases if c["status"] != "completed"]
    if skipped:
        print("talus plot: not drawn (not completed): " + ", ".join(skipped), file=sys.stderr)
    done = [c for c in cases if c["summary"]]
    groups = make_groups(keys, done)
    colours = pressure_colours(done)
    series, studies = series_and_studies(groups)
    if not plot_curves(series, colours, out, "sweep_curves", "shear stage, every case", fmt):
        print("talus plot: no case has a shear stage; strain curves skipped", file=sys.stderr)
    plot_paths(series, colours, out, fmt)
    plot_versus_pressure(groups, done, out, fmt)
    plot_bg_ratio(groups, colours, done, out, fmt)
    for p, study in studies.items():
        if len(study) > 1:
            plot_curves(study, colours, out, "sweep_at_{:g}MPa".format(p / 1e6) if p else "sweep_at_unknown",
                        "shear stage at {}".format(mpa(p)), fmt)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder")
    ap.add_argument("--format", default="png", choices=("png", "svg"))
    args = ap.parse_args(argv)
    out = plot_all(args.folder, args.format)
    print("talus plot: figures in " + out, file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
