"""Figures of a `talus run` result folder into FOLDER/figures/.

    /usr/bin/python3 python/plot_case.py out/deposition [--format png|svg]

Draws what applies to the case's protocol: kinetic energy, coordination number and largest overlap
against time for every case; for a biaxial test (a history with a "shear" stage) the figures of
plot_biaxial.py; otherwise boundary stresses against axial strain (box compression) and a picture of the
final assembly coloured by particle size.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_biaxial  # noqa: E402
import talus_results  # noqa: E402
from talus_results import column, has_data  # noqa: E402


def plot_energy(h, out, fmt, title):
    t = column(h, "time_s")
    if not has_data(t):
        return
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    axes[0].semilogy(t, np.maximum(column(h, "kinetic_energy_j"), 1e-300), color="C0")
    axes[0].set_ylabel("kinetic energy (J)")
    axes[1].plot(t, column(h, "coordination_number"), color="C1")
    axes[1].set_ylabel("coordination number (-)")
    axes[2].plot(t, 100.0 * column(h, "max_overlap_ratio"), color="C2")
    axes[2].set_ylabel("largest overlap / size (%)")
    axes[2].set_xlabel("time (s)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[0].set_title(title)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "energy." + fmt), dpi=130)
    plt.close(fig)


def plot_stress_strain(h, out, fmt, title):
    if not has_data(column(h, "axial_strain")):
        return
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(100.0 * h["axial_strain"], column(h, "syy_pa") / 1e6, label="axial (top/bottom walls)")
    ax.plot(100.0 * h["axial_strain"], column(h, "sxx_pa") / 1e6, label="lateral (side walls)")
    ax.set_xlabel("axial strain (%)")
    ax.set_ylabel("boundary stress (MPa, compression +)")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "stress_strain." + fmt), dpi=130)
    plt.close(fig)


def plot_assembly(folder, out, fmt, title):
    if not os.path.exists(os.path.join(folder, "particles_final.csv")):
        return
    parts = talus_results.read_particles(folder)
    if not parts:
        return
    polys = [p["polygon"] * 1e3 for p in parts]
    sizes = np.array([p["min_feret_m"] * 1e3 for p in parts])
    fig, ax = plt.subplots(figsize=(7, 7))
    coll = PolyCollection(polys, array=sizes, cmap="viridis", edgecolors="k", linewidths=0.3)
    ax.add_collection(coll)
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    fig.colorbar(coll, ax=ax, shrink=0.8, label="min Feret width (mm)")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "assembly_final." + fmt), dpi=130)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder")
    ap.add_argument("--format", default="png", choices=["png", "svg"])
    args = ap.parse_args()
    out = os.path.join(args.folder, "figures")
    os.makedirs(out, exist_ok=True)
    h = talus_results.read_history(args.folder)
    s = talus_results.read_summary(args.folder)
    title = "{} (seed {}, {} particles)".format(s.get("case", "case"), s.get("seed", "?"),
                                                s.get("n_particles_final", "?"))
    plot_energy(h, out, args.format, title)
    if plot_biaxial.is_biaxial(h):
        plot_biaxial.plot_all(args.folder, h, s, out, args.format)
    else:
        plot_stress_strain(h, out, args.format, title)
        plot_assembly(args.folder, out, args.format, title)
    print("talus plot: figures in " + out)


if __name__ == "__main__":
    main()
