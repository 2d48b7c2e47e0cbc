"""fea: a `talus fea` result: the mesh coloured by safety factor, the plastic elements, the first plastic
element, the loads and supports, and the breakage line when the body breaks."""
import json
import os
import xml.etree.ElementTree as ET

import numpy as np
from matplotlib.collections import PolyCollection
from matplotlib.colors import LogNorm

from .common import figure

# Arrow length of the largest load, as a share of the body's size.
ARROW_SHARE = 0.25


def read_result(folder):
    """(result.json as a dict, mesh.vtu cell arrays and points) of a `talus fea` folder."""
    with open(os.path.join(folder, "result.json"), encoding="utf-8") as f:
        result = json.load(f)
    root = ET.parse(os.path.join(folder, "mesh.vtu")).getroot()
    arrays = {a.get("Name"): np.array((a.text or "").split(), dtype=float) for a in root.iter("DataArray")}
    return result, arrays


def _loads_and_supports(ax, result, size):
    """Loads as arrows onto the body (the largest ARROW_SHARE of its size long), supports as triangles
    (pinned, xy) or circles (a roller, one direction held); `paper` supports are the two weakest
    contacts, whose forces the analysis replaces by support reactions."""
    loads = result.get("loads", [])
    largest = max([np.hypot(*l["force"]) for l in loads] + [0.0])
    pinned = set()
    if result.get("support", "").startswith("paper") and len(loads) >= 2:
        order = np.argsort([np.hypot(*l["force"]) for l in loads], kind="stable")
        pinned = set(order[:2].tolist())
    labelled = set()
    for k, l in enumerate(loads):
        at, f = 1e3 * np.array(l["at"]), np.array(l["force"])
        if k in pinned:
            key = "support of the paper method (a weak contact pinned)"
            ax.plot(*at, "^", ms=11, color="tab:orange", mec="k", ls="none",
                    label=None if key in labelled else key)
            labelled.add(key)
            continue
        if largest > 0 and np.hypot(*f) > 0:
            d = ARROW_SHARE * size * f / largest
            ax.update_datalim([at - d])  # the arrow's tail inside the picture
            ax.annotate("", xy=at, xytext=at - d, arrowprops={"arrowstyle": "-|>", "color": "tab:purple",
                                                               "lw": 2})
            ax.text(*(at - d), " {:.3g} kN".format(np.hypot(*f) / 1e3), color="tab:purple", fontsize=8)
    if loads:
        ax.plot([], [], color="tab:purple", lw=2, label="loads (arrows ∝ force)")
    for s in result.get("supports", []):
        at = 1e3 * np.array(s["at"])
        key = "support, fixed in x and y" if s["fix"] == "xy" else "roller, fixed in {}".format(s["fix"])
        ax.plot(*at, "^" if s["fix"] == "xy" else "o", ms=11, color="tab:orange", mec="k", ls="none",
                label=None if key in labelled else key)
        labelled.add(key)


def fea(folder):
    """The figure of a `talus fea` result folder."""
    result, a = read_result(folder)
    pts = a["points"].reshape(-1, 3)[:, :2] * 1e3  # mm
    ne = result["n_elements"]
    tri = a["connectivity"][: 3 * ne].astype(int).reshape(-1, 3)
    sf = np.clip(a["sf"][:ne], 1e-3, 1e3)
    plastic = a["plastic"][:ne] > 0.5
    weak = a["weak"][:ne] > 0.5
    polys = pts[tri]
    size = float(np.max(np.ptp(pts, axis=0)))
    fig, ax = figure(figsize=(8, 6.5))
    pc = PolyCollection(polys, array=sf, cmap="RdYlGn", norm=LogNorm(vmin=max(sf.min(), 1e-2), vmax=max(10.0, sf.max())),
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
        ax.plot(fp["x"] * 1e3, fp["y"] * 1e3, marker="*", ms=14, color="magenta", mec="k", ls="none",
                label="first plastic element ({}, SF {:.3g})".format(fp["mode"], fp["sf"] or float("nan")))
    line = result.get("line")
    if result.get("breaks") and line and "segment" in line:
        seg = np.array(line["segment"]) * 1e3
        ax.plot(seg[:, 0], seg[:, 1], color="tab:blue", lw=2.5, label="breakage line ({}-fit)".format(line["fit"]))
    _loads_and_supports(ax, result, size)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.25)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    verdict = "breaks" if result["breaks"] else "does not break (no breakage line)"
    ax.set_title("Rat {:.3f}, Ind {:.2f}, {}/{} plastic, {} support: {}".format(
        result["rat"], result["ind"], result["n_plastic"], ne, result.get("support", "?"), verdict))
    ax.legend(loc="upper left", fontsize=7, framealpha=0.9)
    return fig
