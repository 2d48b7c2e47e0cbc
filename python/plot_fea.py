#!/usr/bin/python3
"""Figure of a `talus fea` result: the mesh coloured by safety factor, the plastic elements, the first
plastic element and the breakage line.

usage: plot_fea.py DIR [--format png|svg]     (reads DIR/result.json, DIR/mesh.vtu; writes DIR/figures/)
Run with Debian's /usr/bin/python3 (numpy + matplotlib).
"""
import argparse
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402


def vtu_arrays(path):
    """The named ASCII DataArrays of a VTU file written by talus fea, as numpy arrays."""
    text = open(path, encoding="utf-8").read()
    arrays = {}
    for m in re.finditer(r'<DataArray[^>]*Name="([^"]+)"[^>]*>(.*?)</DataArray>', text, re.S):
        arrays[m.group(1)] = np.array(m.group(2).split(), dtype=float)
    return arrays


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--format", default="png", choices=["png", "svg"])
    args = ap.parse_args()
    result = json.load(open(os.path.join(args.dir, "result.json"), encoding="utf-8"))
    a = vtu_arrays(os.path.join(args.dir, "mesh.vtu"))
    pts = a["points"].reshape(-1, 3)[:, :2] * 1000.0  # mm
    ne = result["n_elements"]
    tri = a["connectivity"][: 3 * ne].astype(int).reshape(-1, 3)
    sf = np.clip(a["sf"][:ne], 1e-3, 1e3)
    plastic = a["plastic"][:ne] > 0.5
    weak = a["weak"][:ne] > 0.5

    fig, ax = plt.subplots(figsize=(7.5, 6.0))
    polys = pts[tri]
    pc = PolyCollection(polys, array=sf, cmap="RdYlGn", norm=LogNorm(vmin=max(sf.min(), 1e-2), vmax=max(10.0, sf.max() if np.isfinite(sf.max()) else 10.0)),
                        edgecolors="0.6", linewidths=0.2)
    ax.add_collection(pc)
    fig.colorbar(pc, ax=ax, label="safety factor (Hoek-Brown), log scale")
    if plastic.any():
        ax.add_collection(PolyCollection(polys[plastic], facecolors="none", edgecolors="k", linewidths=0.6,
                                         hatch="////", label="plastic (SF < 1)"))
    if weak.any():
        ax.add_collection(PolyCollection(polys[weak], facecolors="none", edgecolors="tab:blue", linewidths=0.4,
                                         label="weak zone"))
    fp = result.get("first_plastic")
    if fp:
        ax.plot(fp["x"] * 1000, fp["y"] * 1000, marker="*", ms=14, color="magenta", mec="k",
                label=f"first plastic element ({fp['mode']}, SF {fp['sf']:.3g})", ls="none")
    line = result.get("line")
    if line and "segment" in line:
        seg = np.array(line["segment"]) * 1000
        ax.plot(seg[:, 0], seg[:, 1], color="tab:blue", lw=2.5,
                label=f"breakage line ({line['fit']}-fit)")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    verdict = "breaks" if result["breaks"] else "does not break"
    ax.set_title(f"Rat {result['rat']:.3f}, Ind {result['ind']:.2f}, {result['n_plastic']}/{ne} plastic: {verdict}")
    ax.legend(loc="upper left", fontsize=8, framealpha=0.9)
    out = os.path.join(args.dir, "figures")
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "fea." + args.format)
    fig.savefig(path, dpi=150, bbox_inches="tight")
    print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
