"""The shear-band figures (talus.plot.shear_bands) of the 60-particle demo with a weaker rock (so that
particles break): what each draws, checked against the snapshots' data; the non-affine and local-strain kernels on fields whose answer is known."""
import matplotlib
import numpy as np
import pytest
from matplotlib.collections import LineCollection, PolyCollection

import talus
from talus.plot import shear_bands as sb

matplotlib.use("Agg")


@pytest.fixture(scope="module")
def run(breaking):
    return talus.load(breaking)


def square_lattice(n=6, pitch=1.0):
    """Fields of n x n unit squares on a lattice (mm), not moved yet."""
    xy = np.array([(i * pitch, j * pitch) for j in range(n) for i in range(n)], dtype=float)
    polys = [c + 0.45 * np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) for c in xy]
    k = len(xy)
    return {"polys": polys, "centroid": xy.copy(), "displacement": np.zeros((k, 2)), "id": np.arange(k),
            "generation": np.zeros(k, dtype=int), "boundary": np.zeros(k, dtype=bool),
            "rotation": np.zeros(k), "broken": np.zeros(k, dtype=bool)}


def moved(fields, f, shift=(0.0, 0.0)):
    """The fields after the homogeneous deformation x = f X + shift."""
    out = dict(fields)
    x0 = fields["centroid"] - fields["displacement"]
    x = x0 @ np.asarray(f).T + np.asarray(shift)
    out["centroid"], out["displacement"] = x, x - x0
    out["polys"] = [p @ np.asarray(f).T + np.asarray(shift) for p in fields["polys"]]
    return out


def test_nonaffine_of_an_affine_motion_is_zero():
    ea, el = 0.05, -0.02  # shortened by 5 %, widened by 2 %
    f = moved(square_lattice(), np.diag([1 - el, 1 - ea]), shift=(0.3, -0.7))
    np.testing.assert_allclose(sb.nonaffine(f, ea, el), 0.0, atol=1e-12)
    # One particle pushed off the field by (0.1, 0): its non-affine displacement is that, less the mean.
    f["displacement"][7] += (0.1, 0.0)
    f["centroid"][7] += (0.1, 0.0)
    na = sb.nonaffine(f, ea, el)
    np.testing.assert_allclose(na[7], (0.1 - 0.1 / 36, 0.0), atol=1e-12)


def test_local_shear_strain_of_simple_shear_is_its_gamma():
    # x = X + γ Y: small-strain tensor [[0, γ/2], [γ/2, 0]], so ε1 − ε2 = γ for every particle with
    # neighbours on two sides; a rigid rotation adds no shear strain.
    gamma = 0.04
    f = moved(square_lattice(), [[1, gamma], [0, 1]])
    g = sb.local_shear_strain(f)
    assert np.isfinite(g).all()
    np.testing.assert_allclose(g, gamma, rtol=1e-12)
    t = 0.3
    rot = [[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]]
    np.testing.assert_allclose(sb.local_shear_strain(moved(square_lattice(), rot)), 0.0, atol=1e-12)


def test_trajectories_one_line_per_particle_over_the_shear_snapshots(run):
    snaps = sb.shear_snapshots(run)
    assert len(snaps) > 5 and snaps[0].axial_strain == 0.0
    seen = {}
    for s in snaps:
        for i in s.particles().cell_data["id"]:
            seen[i] = seen.get(i, 0) + 1
    fig = sb.trajectories(run)
    ax = fig.axes[0]
    lines = [c for c in ax.collections if isinstance(c, LineCollection)]
    paths = [p for c in lines for p in c.get_segments()]
    assert len(paths) == sum(1 for n in seen.values() if n >= 2)
    assert max(len(p) for p in paths) == len(snaps)
    pts = np.concatenate(paths)
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    assert x0 <= pts[:, 0].min() and pts[:, 0].max() <= x1 and y0 <= pts[:, 1].min() and pts[:, 1].max() <= y1
    # The first point of every path is its particle's centroid in mm at its first shear snapshot.
    start = snaps[0].particles()
    first = dict(zip(start.cell_data["id"], 1e3 * start.centroids()))
    assert sum(any(np.allclose(p[0], c) for c in first.values()) for p in paths[:20]) == 20
    outline = [c for c in ax.collections if isinstance(c, PolyCollection)]
    assert len(outline) == 1 and len(outline[0].get_paths()) == len(first)
    assert ax.get_xlabel() == "x (mm)" and ax.get_ylabel() == "y (mm)"
    assert "{:.2f} %".format(100 * snaps[-1].axial_strain) in ax.get_title()
    assert "{} particles".format(len(paths)) in ax.get_title()


def panels(fig):
    return [a for a in fig.axes if a.get_xlabel() == "x (mm)"]


def test_pictures_at_the_peak_and_at_the_end(run):
    m = sb.moments(run)
    assert m["peak"][0].stamp == "peak"
    peak_strain = run.peak_snapshot.axial_strain
    assert m["peak"][1] == pytest.approx(100 * peak_strain)
    assert m["end"][0] is sb.shear_snapshots(run)[-1]
    fig = sb.rotation_map(run)
    axes = panels(fig)
    assert [a.get_title() for a in axes] == [
        "rotation: peak of sin φ at εa = {:.2f} %".format(100 * peak_strain),
        "rotation: end of shear at εa = {:.2f} %".format(m["end"][1])]
    # Diverging, symmetric about zero, to the 98th percentile of |rotation| over both pictures' particles.
    bar = fig.axes[-1]
    lo, hi = bar.get_ylim()
    rot = np.degrees(np.abs(np.concatenate([s.particles().cell_data["rotation"] for s, _ in m.values()])))
    assert lo == pytest.approx(-hi) and hi == pytest.approx(np.percentile(rot, 98))
    assert 0 < hi <= rot.max()
    # Diverging: strong counter-clockwise rotations red, clockwise blue, none (the ring) white.
    end = [c for c in panels(fig)[1].collections if isinstance(c, PolyCollection)][0].get_facecolor()
    cd = m["end"][0].particles().cell_data
    deg = np.degrees(cd["rotation"])
    assert (end[deg > 0.5 * hi, 0] > end[deg > 0.5 * hi, 2]).all() and (deg > 0.5 * hi).any()
    assert (end[deg < -0.5 * hi, 2] > end[deg < -0.5 * hi, 0]).all() and (deg < -0.5 * hi).any()
    assert (end[cd["boundary"] == 1, :3] > 0.9).all()
    assert bar.get_ylabel().startswith("rotation since the start of shear (°")
    for ax, (snap, _) in zip(axes, (m["peak"], m["end"])):
        coll = [c for c in ax.collections if isinstance(c, PolyCollection)][0]
        cd = snap.particles().cell_data
        assert len(coll.get_paths()) == len(cd["id"])
        # Broken particles (fragments and those that break later) are the ones outlined in red.
        broken = (cd["generation"] > 0) | np.isin(cd["id"], run.breaks["parent_id"])
        red = np.all(coll.get_edgecolor() == [1, 0, 0, 1], axis=1)
        assert red.tolist() == broken.tolist()
        assert broken.any()  # fragments at the end; at the peak fragments or particles that break later


def test_nonaffine_map_range_and_arrows(run):
    fig = sb.nonaffine_map(run)
    m = sb.moments(run)
    tops = []
    for snap, _ in m.values():
        f = sb.load_fields(run, snap)
        ea = snap.axial_strain
        tops.append(np.hypot(*sb.nonaffine(f, ea, sb.lateral_strain_at(run, ea)).T).max())
    bar = fig.axes[-1]
    assert bar.get_ylim() == pytest.approx((0.0, max(tops)))
    assert bar.get_ylabel() == "|non-affine displacement| (mm)"
    for ax, (snap, _) in zip(panels(fig), m.values()):
        arrows = [c for c in ax.collections if c.__class__.__name__ == "Quiver"]
        assert len(arrows) == 1 and arrows[0].N == len(snap.particles().cell_data["id"])


def test_strain_map_range(run):
    fig = sb.strain_map(run)
    m = sb.moments(run)
    top = max(np.nanmax(100 * sb.local_shear_strain(sb.load_fields(run, s))) for s, _ in m.values())
    bar = fig.axes[-1]
    assert bar.get_ylim() == pytest.approx((0.0, top))
    assert [a.get_title().split(":")[0] for a in panels(fig)] == ["local shear strain"] * 2
