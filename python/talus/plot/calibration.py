"""calibration: Rat and Ind at the failure load of each lab test (`talus calibrate`), against ν, σc and the
deviatoric stress, with a straight line fitted to each test type on its own (its r² in the legend) and the
Rat_F (Ind_F) each type recommends: the mean Rat (Ind) of its tests at failure."""
import numpy as np

from .common import column, figure

TYPES = {"unconfined": "tab:blue", "triaxial": "tab:red", "brazilian": "tab:green"}
X_AXES = (("nu", "Poisson's ratio ν (-)", 1.0), ("sigma_c_pa", "σc (MPa)", 1e-6),
          ("deviatoric_pa", "deviatoric stress at failure (MPa)", 1e-6))
OTHER_COLOURS = ("tab:purple", "tab:orange", "tab:brown", "tab:olive")


def line_fit(x, y):
    """Least-squares line y = a + b x: (a, b, r²), or None with fewer than two distinct x."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.size < 2 or np.ptp(x) == 0:
        return None
    b, a = np.polyfit(x, y, 1)
    ss = float(np.sum((y - y.mean()) ** 2))
    r2 = 1.0 - float(np.sum((y - a - b * x) ** 2)) / ss if ss > 0 else 1.0
    return a, b, r2


def colours(types):
    extra = iter(OTHER_COLOURS * 4)
    return {t: TYPES.get(t) or next(extra) for t in types}


def calibration(table):
    """The figure of a calibration.csv DataFrame (talus.load(DIR)'s `calibration` table)."""
    types = list(dict.fromkeys(table["type"]))
    colour = colours(types)
    fig, axes = figure(2, 3, figsize=(14, 8.5), sharey="row")
    recommended = {}
    for r, quantity in enumerate(("rat", "ind")):
        for c, (key, label, scale) in enumerate(X_AXES):
            ax = axes[r][c]
            for t in types:
                sel = table[table["type"] == t]
                x, y = column(sel, key), column(sel, quantity)
                ax.plot(x * scale, y, "o", color=colour[t], label="{} (n = {})".format(t, len(sel)))
                fit = line_fit(x, y)
                if fit is not None:
                    a, b, r2 = fit
                    xx = np.linspace(x.min(), x.max(), 2)
                    ax.plot(xx * scale, a + b * xx, "-", color=colour[t], lw=1,
                            label="{} fit, r² = {:.2f}".format(t, r2))
                mean = float(np.mean(y))
                recommended.setdefault(quantity, {})[t] = mean
                ax.axhline(mean, color=colour[t], ls=":", lw=1.2,
                           label="{}_F from {}: {:.3g}".format(quantity.capitalize(), t, mean))
            ax.set_xlabel(label)
            if c == 0:
                ax.set_ylabel(quantity.capitalize() + " at failure (-)")
            ax.legend(fontsize=6.5)
            ax.grid(alpha=0.3)
    text = ", ".join("{} {:.3f}".format(t, v) for t, v in recommended.get("rat", {}).items())
    fig.suptitle("Calibration: Rat and Ind at the failure load, a line per test type\n"
                 "Rat_F each test type recommends (its mean Rat at failure): " + text, fontsize=10)
    return fig
