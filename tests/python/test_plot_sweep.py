"""The study figures of a sweep with seeds: error bars from sweep_aggregate.csv, legends that name what
varies, ranges that do not exaggerate, a title that says what is drawn."""
import os

import numpy as np
import pytest

import talus
from talus.plot import common, draw_sweep
from talus.plot import sweep as sw


@pytest.fixture(scope="module")
def study(study):
    """conftest's sweep: two pressures, with and without breakage, three seeds each."""
    return sw.Study(talus.load_sweep(study))


def test_groups_are_named_by_what_varies(study):
    assert [g["label"] for g in study.groups] == ["with breakage", "without breakage"]
    assert [len(g["configs"]) for g in study.groups] == [2, 2]
    assert study.seeds() == (3, 3)


def test_phi_max_error_bars_are_the_95_percent_intervals(study):
    ax = sw.phi_max(study).axes[0]
    bars = ax.containers
    assert len(bars) == 2  # one errorbar set per group
    agg = study.configs.set_index("configuration")
    for g, bar in zip(study.groups, bars):
        line, _, (vertical,) = bar.lines
        np.testing.assert_allclose(line.get_xdata(), [1.0, 2.0])
        means = [agg.loc[c, "phi_max_deg_mean"] for c in g["configs"]]
        np.testing.assert_allclose(line.get_ydata(), means)
        for seg, c in zip(vertical.get_segments(), g["configs"]):
            assert seg[0][1] == pytest.approx(agg.loc[c, "phi_max_deg_ci95_low"])
            assert seg[1][1] == pytest.approx(agg.loc[c, "phi_max_deg_ci95_high"])
    legend = ax.get_legend()
    assert legend.get_title().get_text() == "mean of 3 seeds, 95 % interval"
    assert [t.get_text() for t in legend.get_texts()] == ["with breakage", "without breakage"]
    lo, hi = ax.get_ylim()
    assert hi - lo >= 2.0


def test_a_small_difference_is_not_stretched_over_the_axis():
    lo, hi = common.min_span_limits([47.6, 48.5], 2.0)  # issue 26: 0.8° filled the whole axis
    assert (lo, hi) == pytest.approx((47.05, 49.05))
    lo, hi = common.min_span_limits([10.0, 30.0], 2.0)
    assert lo < 10.0 and hi > 30.0 and hi - lo < 1.2 * 20.0
    assert common.log_limits([0.0, 0.0, 1e-6, 1e-3]) == pytest.approx((1e-6 / 10 ** 0.1, 1e-3 * 10 ** 0.1))


def test_curves_title_is_true_and_every_case_is_drawn(study, tmp_path):
    n = sum(len(c) for c in study.cases.values())
    assert n == 12
    fig = sw.curves(study, study.groups, "shear stage: every completed case ({})".format(n))
    ax = fig.axes[0]
    thin = [l for l in ax.lines if l.get_linewidth() < 1.0]
    thick = [l for l in ax.lines if l.get_linewidth() > 2.0]
    assert len(thin) == 12 and len(thick) == 4  # every seed, and each configuration's mean
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts == ["σ3 = 1 MPa", "σ3 = 2 MPa", "with breakage", "without breakage", "thin: each seed",
                     "thick: mean over 3 seeds"]
    written = draw_sweep(study.sweep, str(tmp_path), "png")
    expected = ["sweep_curves.png", "sweep_paths.png", "sweep_phi_max.png"]
    if study.sweep.completed()["n_break_events"].gt(0).any():  # breakage figures only where something broke
        expected += ["sweep_breakage.png", "sweep_bg_ratio.png"]
    assert sorted(os.path.basename(p) for p in written) == sorted(expected)


def test_mean_curve_on_the_common_range():
    x = np.linspace(0, 1, 11)
    grid, y = sw.mean_curve([(x, 2 * x), (x[:6], 4 * x[:6])], n=6)
    np.testing.assert_allclose(grid, np.linspace(0, 0.5, 6))
    np.testing.assert_allclose(y, 3 * grid)


def test_a_sweep_without_aggregates_draws_each_case_alone(study, tmp_path):
    # A sweep folder written before sweep_aggregate.csv existed: each case is its own configuration.
    import shutil

    copy = tmp_path / "old"
    shutil.copytree(study.sweep.folder, copy)
    os.remove(copy / "sweep_aggregate.csv")
    old = sw.Study(talus.load_sweep(copy))
    assert len(old.configs) == 12 and old.seeds() == (1, 1)
    ax = sw.phi_max(old).axes[0]
    assert len(ax.containers) == 2  # with and without breakage, each case a point without an error bar
    cases = old.sweep.completed()
    with_breakage = cases[cases["breakage.enabled"]]["phi_max_deg"]
    np.testing.assert_allclose(sorted(ax.containers[0].lines[0].get_ydata()), sorted(with_breakage))
    assert ax.get_legend().get_title().get_text() == "one seed per point (no interval)"
