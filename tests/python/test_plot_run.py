"""The figures of a biaxial run (the 60-particle demo): what each draws, checked against the run's data."""
import os
import shutil
import subprocess

import matplotlib
import numpy as np
import pytest
from matplotlib.collections import LineCollection

import talus
from conftest import TALUS
from talus.plot import assembly, biaxial, case

matplotlib.use("Agg")


@pytest.fixture(scope="module")
def run(demo):
    return talus.load(demo)


def shear(run):
    h = run.history
    return h[h["stage"] == "shear"]


def test_energy_log_axis_spans_the_data_not_the_zeros(run):
    fig = case.energy(run)
    ax = fig.axes[0]
    ke = run.history["kinetic_energy_j"].to_numpy()
    assert (ke == 0).any()  # the demo starts at rest: the zeros a log axis cannot show
    positive = ke[ke > 0]
    lo, hi = ax.get_ylim()
    assert positive.min() / 1.3 < lo <= positive.min()
    assert positive.max() <= hi < positive.max() * 1.3
    assert ax.get_yscale() == "log"
    assert len(ax.lines[0].get_xdata()) == len(positive)
    assert [a.get_ylabel() for a in fig.axes] == ["kinetic energy (J)", "coordination number (-)",
                                                  "largest overlap / size (%)"]


def test_response_panels_and_the_phi_max_label_in_a_legend(run):
    fig = biaxial.response(run)
    axes = fig.axes
    assert len(axes) == 4
    assert [a.get_title() for a in axes] == ["deviatoric stress", "mobilised friction", "volume change",
                                             "breakage"]
    s = shear(run)
    q = axes[0].lines[0]
    np.testing.assert_allclose(q.get_xdata(), 100 * s["axial_strain"])
    np.testing.assert_allclose(q.get_ydata(), s["q_pa"] / 1e6)
    af = axes[1]
    assert len(af.texts) == 0  # no free text that could overprint a tick label
    labels = [t.get_text() for t in af.get_legend().get_texts()]
    phi = run.summary["phi_max_deg"]
    ea = 100 * s["axial_strain"].to_numpy()[np.argmax(s["sin_phi"].to_numpy())]
    assert labels[1] == "φmax = {:.1f}° at εa = {:.2f} %".format(phi, ea)
    assert "shear stage" in fig._suptitle.get_text()


def test_stress_ratio_curve(run):
    fig = biaxial.stress_ratio(run)
    ax = fig.axes[0]
    s = shear(run)
    ratio = (s["sigma1_pa"] / s["sigma3_pa"]).to_numpy()
    np.testing.assert_allclose(ax.lines[0].get_ydata(), ratio)
    np.testing.assert_allclose(ax.lines[1].get_ydata(), [ratio.max()])
    assert ax.get_ylabel() == "principal stress ratio σ1/σ3 (-)"
    assert ax.get_xlabel() == "axial strain (%)"
    assert "(σ1/σ3)max = {:.2f}".format(ratio.max()) in ax.get_legend().get_texts()[1].get_text()


def test_paths_shear_v_p_on_its_own_axes(run):
    fig = biaxial.paths(run)
    aq, avs, ava = fig.axes
    assert [a.get_title() for a in fig.axes] == ["q–p path, every stage", "v–p path, shear stage",
                                                 "v–p path, every stage"]
    v_shear = shear(run)["specific_volume"]
    lo, hi = avs.get_ylim()
    span = v_shear.max() - v_shear.min()
    assert lo <= v_shear.min() and hi >= v_shear.max()
    assert hi - lo < 1.5 * span  # fitted to the shear path, not to the loose placement
    v_all = run.history["specific_volume"]
    assert ava.get_ylim()[1] >= v_all.max() > v_shear.max() + 1.0  # the whole path, placement included
    stages = [l.get_label() for l in ava.lines if not l.get_label().startswith("_")]
    assert stages == ["compaction", "relaxation", "confining", "shear", "peak sin φ"]


def test_grading_two_curves(run):
    ax = biaxial.grading(run).axes[0]
    assert [l.get_label() for l in ax.lines] == ["before", "after"]
    assert ax.get_ylim() == (0.0, 100.0)
    psd = run.psd_final
    np.testing.assert_allclose(ax.lines[1].get_xdata(), 1e3 * psd["sieve_size_m"][psd["sieve_size_m"] > 0])


def test_peak_picture_titled_with_its_own_strain(demo, tmp_path):
    # A run without the snapshot saved at the peak draws the nearest periodic one, titled with its own strain.
    copy = tmp_path / "run"
    shutil.copytree(demo, copy)
    os.remove(copy / "vtk" / "particles_peak.vtp")
    run = talus.load(copy)
    chosen = assembly.chosen_snapshots(run)
    snap, title = chosen["peak"]
    s = shear(run)
    true_peak = 100 * s["axial_strain"].to_numpy()[np.argmax(s["sin_phi"].to_numpy())]
    own = 100 * assembly.strain_at(run.history, snap.time_s)
    assert title == "peak of sin φ: snapshot at εa = {:.2f} % (the peak is at εa = {:.2f} %)".format(own,
                                                                                                   true_peak)
    fig = assembly.picture(run, snap, title)
    assert title in fig.axes[0].get_title()


def test_peak_picture_from_the_saved_peak_snapshot(demo):
    # A run with vtk/particles_peak.vtp (the snapshot saved at the row of the peak) draws that one, titled
    # with the peak's strain.
    run = talus.load(demo)
    peak, title = assembly.chosen_snapshots(run)["peak"]
    assert peak.stamp == "peak" and peak.particles_path.endswith("particles_peak.vtp")
    s = shear(run)
    assert title == "peak of sin φ: εa = {:.2f} %".format(
        100 * s["axial_strain"].to_numpy()[np.argmax(s["sin_phi"].to_numpy())])


def test_force_chains_scaled_to_each_picture(run):
    snap, title = assembly.chosen_snapshots(run)["start"]
    fig = assembly.picture(run, snap, title)
    chains = [c for c in fig.axes[0].collections if isinstance(c, LineCollection)][0]
    widths = chains.get_linewidths()
    assert max(widths) == pytest.approx(assembly.MAX_CHAIN_WIDTH)
    force = snap.contacts().cell_data["normal_force_n"]
    assert "largest normal force {:.3g} N".format(force.max()) in fig.axes[0].get_title()
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "normal force: width ∝ force, scaled to each picture's largest" in legend


@pytest.fixture(scope="module")
def plotted(demo, tmp_path_factory):
    """`talus plot` of a copy of the demo in a folder with awkward characters (drawn once: the GIF alone
    takes most of the time): the program finds the package itself (no PYTHONPATH given) and passes the
    path unquoted."""
    copy = tmp_path_factory.mktemp("plotted") / "it's a run"
    shutil.copytree(demo, copy)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "TALUS_PYTHON_DIR")}
    r = subprocess.run([TALUS, "plot", str(copy)], capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    return copy


def test_shear_gif_is_large_with_many_frames(run, plotted):
    from PIL import Image

    # Every snapshot of the shear stage (strain_at is NaN outside it), and those nearest its ends.
    in_shear = [s for s in run.snapshots if np.isfinite(assembly.strain_at(run.history, s.time_s))]
    with Image.open(plotted / "figures" / "shear.gif") as im:
        assert im.size[0] >= 800 and im.size[1] >= 800
        assert len(in_shear) <= im.n_frames <= len(in_shear) + 2
        assert im.n_frames > 12


def test_talus_plot_draws_every_figure_into_a_folder_with_awkward_characters(plotted):
    names = sorted(os.listdir(plotted / "figures"))
    assert names == sorted(["energy.png", "biaxial_stress_strain.png", "biaxial_stress_ratio.png",
                            "biaxial_volumetric_breakage.png", "biaxial_paths.png", "grading.png",
                            "assembly_start.png", "assembly_peak.png", "assembly_end.png", "shear.gif",
                            "shear_trajectories.png", "shear_nonaffine.png", "shear_rotation.png",
                            "shear_strain.png"])
