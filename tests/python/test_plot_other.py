"""Figures of box compression, deposition, `talus fea` and `talus calibrate` folders: what they draw."""
import json
import os

import numpy as np
import pytest
from matplotlib.collections import LineCollection

import talus
from conftest import EXAMPLES, run_case, talus as run_talus
from talus.plot import assembly, calibration, case, fea


@pytest.fixture(scope="module")
def deposition(tmp_path_factory):
    return talus.load(run_case(tmp_path_factory.mktemp("dep") / "run", "deposition.toml", "sample.n_particles=30",
                               "test.max_steps=20000", "output.vtk_every=2000"))


def test_box_compression_stresses(tmp_path):
    run = talus.load(run_case(tmp_path / "box", "crush_box.toml", "sample.n_particles=30",
                              "test.axial_strain_max=0.02"))
    ax = case.box_stress_strain(run).axes[0]
    assert [l.get_label() for l in ax.lines] == ["axial (top/bottom walls)", "lateral (side walls)"]
    np.testing.assert_allclose(ax.lines[0].get_ydata(), run.history["syy_pa"] / 1e6)


def test_deposition_picture_draws_the_walls(deposition):
    fig = assembly.final_picture(deposition)
    walls = [c for c in fig.axes[0].collections if isinstance(c, LineCollection)][1]
    segments = walls.get_segments()
    # The box of the deposition runs from x = 0 to its width and from y = 0: the side walls and the floor
    # carry the settled sample; the lid well above it is touched by none.
    assert len(segments) == 3
    xs = sorted(s[0][0] for s in segments if s[0][0] == s[1][0])
    ys = [s[0][1] for s in segments if s[0][1] == s[1][1]]
    assert len(xs) == 2 and len(ys) == 1
    assert xs[0] == pytest.approx(0.0, abs=0.1)  # mm: within the contact overlap of the wall line
    assert ys[0] == pytest.approx(0.0, abs=0.1)
    verts = np.concatenate([1e3 * v for v in deposition.particles["vertices"]])
    assert xs[1] == pytest.approx(verts[:, 0].max(), abs=0.1)
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "walls (where particles touch them)" in legend


def test_walls_of_contact_segments():
    seg = np.array([[[5, 5], [0, 5.1]], [[5, 5], [10, 4.9]], [[5, 5], [5.2, 0]], [[6, 4], [0.1, 4]]])
    assert assembly.walls_of(seg) == [("x", pytest.approx(0.05)), ("x", 10.0), ("y", 0.0)]
    assert assembly.walls_of(np.zeros((0, 2, 2))) == []


def fea_folder(tmp_path, name):
    out = tmp_path / name
    run_talus("fea", os.path.join(EXAMPLES, "fea", name + ".toml"), "--out", str(out))
    return str(out)


def labels(ax):
    return [t.get_text() for t in ax.get_legend().get_texts()]


def test_fea_breaking_body_has_its_line_and_the_paper_supports(tmp_path):
    folder = fea_folder(tmp_path, "particle_paper")
    result = json.load(open(os.path.join(folder, "result.json")))
    assert result["breaks"]
    ax = fea.fea(folder).axes[0]
    assert "breakage line ({}-fit)".format(result["line"]["fit"]) in labels(ax)
    assert "support of the paper method (a weak contact pinned)" in labels(ax)
    arrows = [t for t in ax.texts if t.get_text() == ""]  # annotate() arrows have no text
    assert len(arrows) == len(result["loads"]) - 2  # the two weakest contacts are pinned instead
    assert "paper support: breaks" in ax.get_title()


def test_fea_body_that_holds_draws_no_line_but_its_loads_and_supports(tmp_path):
    folder = fea_folder(tmp_path, "beam")
    result = json.load(open(os.path.join(folder, "result.json")))
    assert not result["breaks"]
    ax = fea.fea(folder).axes[0]
    assert not any(l.startswith("breakage line") for l in labels(ax))
    assert "does not break (no breakage line)" in ax.get_title()
    assert "support, fixed in x and y" in labels(ax) and "roller, fixed in y" in labels(ax)
    assert len([t for t in ax.texts if t.get_text() == ""]) == len(result["loads"]) == 1
    assert "loads (arrows ∝ force)" in labels(ax)


def test_calibration_fitted_per_test_type(tmp_path):
    out = tmp_path / "cal"
    run_talus("calibrate", os.path.join(EXAMPLES, "lab_tests.toml"), "--out", str(out), "--no-plot", "--quiet")
    table = talus.load(out).calibration
    fig = calibration.calibration(table)
    ax = fig.axes[0]  # Rat against ν
    text = labels(ax)
    for t, sel in table.groupby("type", sort=False):
        mean = sel["rat"].mean()
        assert "Rat_F from {}: {:.3g}".format(t, mean) in text
        fit = calibration.line_fit(sel["nu"], sel["rat"])
        if fit is not None:
            assert "{} fit, r² = {:.2f}".format(t, fit[2]) in text
        assert "{} {:.3f}".format(t, mean) in fig._suptitle.get_text()
    # The line fitted to the unconfined tests alone, by hand: least squares of rat on nu.
    u = table[table["type"] == "unconfined"]
    x, y = u["nu"].to_numpy(), u["rat"].to_numpy()
    b = np.sum((x - x.mean()) * (y - y.mean())) / np.sum((x - x.mean()) ** 2)
    a, slope, _ = calibration.line_fit(x, y)
    assert slope == pytest.approx(b, rel=1e-9) and a == pytest.approx(y.mean() - b * x.mean(), rel=1e-9)
