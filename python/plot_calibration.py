#!/usr/bin/python3
"""Figures of a `talus calibrate` result: Rat and Ind at failure per test type, and against nu, sigma_c and
the deviatoric stress with the fitted lines of summary.json.

usage: plot_calibration.py DIR [--format png|svg]   (reads DIR/calibration.csv, DIR/summary.json)
Run with Debian's /usr/bin/python3 (numpy + matplotlib).
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

TYPES = {"unconfined": "tab:blue", "triaxial": "tab:red", "brazilian": "tab:green"}
AXES = [("nu", "Poisson's ratio nu", 1.0), ("sigma_c_pa", "sigma_c (MPa)", 1e-6),
        ("deviatoric_pa", "deviatoric stress at failure (MPa)", 1e-6)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--format", default="png", choices=["png", "svg"])
    args = ap.parse_args()
    rows = list(csv.DictReader(open(os.path.join(args.dir, "calibration.csv"), encoding="utf-8")))
    summary = json.load(open(os.path.join(args.dir, "summary.json"), encoding="utf-8"))
    fig, axes = plt.subplots(2, 3, figsize=(13, 7.5), sharey="row")
    for r, quantity in enumerate(["rat", "ind"]):
        for c, (key, label, scale) in enumerate(AXES):
            ax = axes[r][c]
            for t, colour in TYPES.items():
                sel = [row for row in rows if row["type"] == t]
                if sel:
                    ax.plot([float(s[key]) * scale for s in sel], [float(s[quantity]) for s in sel], "o",
                            color=colour, label=t)
            fit = summary["fits"].get(f"{quantity}_vs_{key}", {})
            if fit.get("slope") is not None:
                xs = np.array([float(row[key]) for row in rows])
                xx = np.linspace(xs.min(), xs.max(), 2)
                ax.plot(xx * scale, fit["intercept"] + fit["slope"] * xx, "k--", lw=1,
                        label=f"fit, r2 = {fit['r2']:.2f}")
            ax.set_xlabel(label)
            if c == 0:
                ax.set_ylabel(quantity.capitalize() + " at failure")
            ax.legend(fontsize=7)
            ax.grid(alpha=0.3)
    means = summary.get("mean_by_type", {})
    text = "; ".join(f"{t}: Rat {m['rat']:.3f}, Ind {m['ind']:.2f} (n={m['n']})" for t, m in means.items())
    fig.suptitle("Calibration: Rat and Ind at the failure load\nmeans - " + text, fontsize=10)
    out = os.path.join(args.dir, "figures")
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "calibration." + args.format)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
