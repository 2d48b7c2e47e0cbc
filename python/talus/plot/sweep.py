"""Figures of a `talus sweep` folder (docs/sweeps.md). A configuration is the set of cases that differ only
in their seed; a group is the set of configurations that share every key but the confining pressure (with
and without breakage, a rock, a Rat_F). A colour per confining pressure, a line style and a marker per
group, and a legend that names what sets each group apart. Figures against the pressure show each
configuration's mean over its seeds with its 95 % interval (sweep_aggregate.csv) as an error bar."""
import numpy as np
from matplotlib.lines import Line2D

from .common import column, figure, has_data, min_span_limits

PRESSURE_KEY = "test.confining_pressure"
BREAKAGE_KEY = "breakage.enabled"
SEED_KEY = "sample.seed"
LINE_STYLES = ["-", "--", ":", "-.", (0, (5, 1, 1, 1)), (0, (1, 3)), (0, (8, 2)), (0, (3, 1, 1, 1, 1, 1))]
MARKERS = ["o", "s", "^", "v", "D", "P", "X", "*"]
# Keys whose values are stresses or moduli in Pa, shown in MPa or GPa in labels.
PASCAL_KEYS = ("test.confining_pressure", "rock.sigma_c", "rock.E", "test.compaction_stress")
# The smallest range of the value axis of the figures against pressure: a smaller scatter is drawn within
# it instead of being stretched over the whole axis (a 0.8° difference must not look like 20°).
MIN_SPAN = {"phi_max_deg": 2.0, "q_max_pa": 0.5e6, "breakage_percent_final": 2.0, "marsal_bg_final": 2.0}
CURVES = (("q_pa", 1e-6, "deviatoric stress q = σ1 − σ3 (MPa)"),
          ("sin_phi", 1.0, "sin φ = (σ1 − σ3)/(σ1 + σ3) (-)"),
          ("volumetric_strain", 100.0, "volumetric strain (%, dilation +)"),
          ("marsal_bg", 1.0, "Marsal Bg (%)"))


def pretty(key, value):
    """A key and its value as a legend names them: 'with breakage', 'sigma_c 150 MPa', 'rat_f 0.3'."""
    if key == BREAKAGE_KEY:
        return "with breakage" if str(value).lower() == "true" else "without breakage"
    leaf = key.rsplit(".", 1)[-1]
    try:
        v = float(value)
    except (TypeError, ValueError):
        return "{} {}".format(leaf, value)
    if key in PASCAL_KEYS:
        return "{} {:g} {}".format(leaf, v / 1e9 if v >= 1e9 else v / 1e6, "GPa" if v >= 1e9 else "MPa")
    return "{} {:g}".format(leaf, v)


class Study:
    """The completed configurations of a sweep, their groups, and the colours and styles of the figures."""

    def __init__(self, sweep):
        self.sweep = sweep
        done = sweep.completed()
        agg = sweep.aggregates
        if agg is None:  # a sweep written before sweep_aggregate.csv: each case its own configuration
            agg = done.drop(columns="configuration").rename(columns={"case": "configuration"}).assign(n_seeds=1)
            for f in MIN_SPAN:
                if f in agg:
                    agg[f + "_mean"] = agg[f]
        self.configs = agg[agg["n_seeds"] > 0].reset_index(drop=True)
        self.cases = {c: done[done["configuration"] == c] for c in self.configs["configuration"]}
        self.keys = [k for k in sweep.keys if k not in (SEED_KEY, PRESSURE_KEY) and k in self.configs]
        self.pressure = {c: self._pressure(c, row) for c, row in zip(self.configs["configuration"],
                                                                      self.configs.to_dict("records"))}
        self.groups = self._groups()
        ps = sorted({p for p in self.pressure.values() if p is not None})
        cmap = __import__("matplotlib.pyplot", fromlist=["get_cmap"]).get_cmap("viridis")
        self.colours = {p: cmap(0.85 * k / max(len(ps) - 1, 1)) for k, p in enumerate(ps)}

    def _pressure(self, config, row):
        """σ3 (Pa) of a configuration: its sweep.csv value, else its first case's summary.json."""
        v = row.get(PRESSURE_KEY)
        if v is not None and np.isfinite(float(v)):
            return float(v)
        for name in self.cases[config]["case"]:
            p = self.sweep.runs[name].summary.get("confining_pressure_pa")
            if isinstance(p, (int, float)):
                return float(p)
        return None

    def _groups(self):
        """Groups in order of first appearance, each labelled by the values that set it apart: breakage
        on or off where that varies, and every other key where it differs from the most common value."""
        rows = self.configs.to_dict("records")
        varying = [k for k in self.keys if len({str(r[k]) for r in rows}) > 1]
        common = {}
        for k in varying:
            values = [str(r[k]) for r in rows]
            common[k] = max(set(values), key=values.count)
        groups = {}
        for r in rows:
            groups.setdefault(tuple(str(r[k]) for k in varying), []).append(r["configuration"])
        out = []
        for n, (values, members) in enumerate(groups.items()):
            parts = [pretty(k, v) for k, v in zip(varying, values) if k == BREAKAGE_KEY or v != common[k]]
            if not parts and varying:
                parts = ["reference " + ", ".join(pretty(k, common[k]) for k in varying if k != BREAKAGE_KEY)]
            out.append({"label": ", ".join(parts) or "every configuration", "configs": members,
                        "style": LINE_STYLES[n % len(LINE_STYLES)], "marker": MARKERS[n % len(MARKERS)]})
        return out

    def seeds(self):
        """The largest and smallest number of completed seeds of a configuration."""
        n = self.configs["n_seeds"]
        return int(n.min()), int(n.max())

    def colour(self, config):
        return self.colours.get(self.pressure[config], "k")


def _mpa(p):
    return "σ3 = {:g} MPa".format(p / 1e6) if p is not None else "σ3 unknown"


def _legend(ax, study, groups, seeds_note=True):
    shown = {study.pressure[c] for g in groups for c in g["configs"]}
    handles = [Line2D([], [], color=c, lw=2, label=_mpa(p)) for p, c in study.colours.items() if p in shown]
    handles += [Line2D([], [], color="k", ls=g["style"], marker=g["marker"], ms=4, label=g["label"])
                for g in groups]
    lo, hi = study.seeds()
    if seeds_note and hi > 1:
        handles.append(Line2D([], [], color="0.5", lw=0.7, label="thin: each seed"))
        handles.append(Line2D([], [], color="0.5", lw=2.2, label="thick: mean over {} seeds".format(
            hi if lo == hi else "{}–{}".format(lo, hi))))
    ax.legend(handles=handles, fontsize=7)


def _shear(run):
    h = run.history
    if h is None or "stage" not in h:
        return None
    rows = (h["stage"] == "shear").to_numpy()
    if not rows.any() or not has_data(column(h, "axial_strain")[rows]):
        return None
    return h, rows


def mean_curve(curves, n=200):
    """The mean of several (x, y) curves on a common grid over the x range they all cover."""
    lo = max(float(np.nanmin(x)) for x, _ in curves)
    hi = min(float(np.nanmax(x)) for x, _ in curves)
    if not hi > lo:
        return None
    grid = np.linspace(lo, hi, n)
    ys = [np.interp(grid, x[np.isfinite(x) & np.isfinite(y)], y[np.isfinite(x) & np.isfinite(y)])
          for x, y in curves]
    return grid, np.mean(ys, axis=0)


def curves(study, groups, title):
    """q, sin φ, εv and Bg against εa (shear stage) of every completed case of `groups`: each seed
    thin, and the mean over a configuration's seeds thick."""
    fig, axes = figure(2, 2, figsize=(12, 9), sharex=True)
    for ax, (col, scale, ylabel) in zip(axes.flat, CURVES):
        for g in groups:
            for config in g["configs"]:
                runs = [study.sweep.runs[n] for n in study.cases[config]["case"] if n in study.sweep.runs]
                drawn = []
                for run in runs:
                    s = _shear(run)
                    if s is None:
                        continue
                    h, rows = s
                    x, y = 100 * column(h, "axial_strain")[rows], scale * column(h, col)[rows]
                    drawn.append((x, y))
                    ax.plot(x, y, ls=g["style"], color=study.colour(config), lw=0.7 if len(runs) > 1 else 1.4,
                            alpha=0.6 if len(runs) > 1 else 1.0)
                m = mean_curve(drawn) if len(drawn) > 1 else None
                if m is not None:
                    ax.plot(*m, ls=g["style"], color=study.colour(config), lw=2.2)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("axial strain (%)")
    _legend(axes[0][0], study, groups)
    fig.suptitle(title)
    return fig


def paths(study):
    """sweep_paths: q-p and v-p paths of the shear stage of every completed case."""
    fig, (aq, av) = figure(1, 2, figsize=(12, 5))
    for g in study.groups:
        for config in g["configs"]:
            for name in study.cases[config]["case"]:
                s = _shear(study.sweep.runs[name])
                if s is None:
                    continue
                h, rows = s
                p = column(h, "p_pa")[rows] / 1e6
                style = {"ls": g["style"], "color": study.colour(config), "lw": 1.0}
                aq.plot(p, column(h, "q_pa")[rows] / 1e6, **style)
                av.plot(p, column(h, "specific_volume")[rows], **style)
    aq.set_ylabel("deviatoric stress q (MPa)")
    av.set_ylabel("specific volume v = 1 + e (-)")
    for ax in (aq, av):
        ax.set_xlabel("mean stress p = (σ1 + 2σ3)/3 (MPa)")
        ax.grid(True, alpha=0.3)
    aq.set_title("q–p paths, shear stage")
    av.set_title("v–p paths, shear stage")
    _legend(aq, study, study.groups, seeds_note=False)
    return fig


def against_pressure(ax, study, figure_name, scale=1.0):
    """The configurations' mean of `figure_name` against σ3 (MPa), a line per group, with the 95 %
    interval of the mean as an error bar where there are two seeds or more; the value axis spans at
    least MIN_SPAN. Returns the number of groups drawn."""
    rows = {r["configuration"]: r for r in study.configs.to_dict("records")}
    values, drawn = [], 0
    for g in study.groups:
        pts = []
        for c in g["configs"]:
            r, p = rows[c], study.pressure[c]
            mean = float(r.get(figure_name + "_mean", np.nan))
            if p is None or not np.isfinite(mean):
                continue
            lo, hi = (float(r.get(figure_name + k, np.nan)) for k in ("_ci95_low", "_ci95_high"))
            pts.append((p / 1e6, scale * mean, scale * lo, scale * hi))
        if not pts:
            continue
        pts.sort()
        x, y, lo, hi = (np.array(v) for v in zip(*pts))
        err = np.vstack([np.where(np.isfinite(lo), y - lo, 0.0), np.where(np.isfinite(hi), hi - y, 0.0)])
        ax.errorbar(x, y, yerr=err, ls=g["style"] if len(pts) > 1 else "none", marker=g["marker"], color="k",
                    capsize=3, label=g["label"])
        values += [v for v in np.concatenate([y, lo, hi]) if np.isfinite(v)]
        drawn += 1
    limits = min_span_limits(values, scale * MIN_SPAN.get(figure_name, 0.0))
    if limits:
        ax.set_ylim(*limits)
    ax.set_xlabel("confining pressure σ3 (MPa)")
    ax.grid(True, alpha=0.3)
    lo, hi = study.seeds()
    if hi == 1:
        what = "one seed per point (no interval)"
    else:
        what = "mean of {} seeds, 95 % interval".format(hi if lo == hi else "{}–{}".format(lo, hi))
    ax.legend(fontsize=7, title=what, title_fontsize=7)
    return drawn


def phi_max(study):
    """sweep_phi_max: φmax against σ3."""
    fig, ax = figure(figsize=(7, 5))
    against_pressure(ax, study, "phi_max_deg")
    ax.set_ylabel("peak friction angle φmax (°)")
    ax.set_title("φmax against confining pressure")
    return fig


def breakage(study):
    """sweep_breakage: the broken share of the originals and Marsal's Bg at the end against σ3."""
    fig, (ab, ag) = figure(1, 2, figsize=(12, 5))
    against_pressure(ab, study, "breakage_percent_final")
    ab.set_ylabel("broken original particles at the end (%)")
    against_pressure(ag, study, "marsal_bg_final")
    ag.set_ylabel("Marsal Bg at the end (%)")
    fig.suptitle("breakage against confining pressure")
    return fig


def ratio_max(run):
    """(σ1/σ3)max over the shear stage of a run, NaN without one."""
    s = _shear(run)
    if s is None:
        return np.nan
    h, rows = s
    s1, s3 = column(h, "sigma1_pa")[rows], column(h, "sigma3_pa")[rows]
    ok = np.isfinite(s1) & np.isfinite(s3) & (s3 > 0)
    return float(np.max(s1[ok] / s3[ok])) if ok.any() else np.nan


def bg_ratio(study):
    """sweep_bg_ratio: Bg at the end against (σ1/σ3)max, a point per completed case."""
    fig, ax = figure(figsize=(7, 5))
    for g in study.groups:
        for config in g["configs"]:
            for name, bg in zip(study.cases[config]["case"], study.cases[config]["marsal_bg_final"]):
                x = ratio_max(study.sweep.runs[name])
                if np.isfinite(x) and np.isfinite(bg):
                    ax.plot(x, bg, ls="none", marker=g["marker"], color=study.colour(config))
    ax.set_xlabel("(σ1/σ3)max (-)")
    ax.set_ylabel("Marsal Bg at the end (%)")
    ax.set_title("Marsal breakage factor against peak stress ratio, every case")
    ax.grid(True, alpha=0.3)
    handles = [Line2D([], [], ls="none", marker="o", color=c, label=_mpa(p)) for p, c in study.colours.items()]
    handles += [Line2D([], [], ls="none", marker=g["marker"], color="k", label=g["label"]) for g in study.groups]
    ax.legend(handles=handles, fontsize=7)
    return fig


def studies_at_one_pressure(study):
    """{σ3: groups}: at each pressure where a group was run at that pressure only (the rock and Rat_F
    studies), those groups with the configurations of the other groups at that pressure."""
    def pressures(g):
        return {study.pressure[c] for c in g["configs"]}

    series = [g for g in study.groups if len(pressures(g)) > 1]
    out = {}
    for g in study.groups:
        if g in series:
            continue
        p = next(iter(pressures(g)))
        out.setdefault(p, [])
        out[p].append(g)
    for p, own in out.items():
        reference = [dict(s, configs=[c for c in s["configs"] if study.pressure[c] == p]) for s in series]
        out[p] = [r for r in reference if r["configs"]] + own
    return {p: gs for p, gs in out.items() if len(gs) > 1 and series}
