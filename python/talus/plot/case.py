"""Figures of one `talus run` folder: energy, coordination and overlap for every case; the biaxial figures
for a test with a shear stage; boundary stresses and the final assembly otherwise. `draw(run, out, fmt)`
writes them all into `out`."""
import os
import sys

from . import assembly, biaxial, shear_bands
from .common import column, figure, has_data, log_limits, save


def title_of(run):
    s = run.summary
    return "{} (seed {}, {} particles)".format(s.get("case", "case"), s.get("seed", "?"),
                                               s.get("n_particles_final", "?"))


def energy(run):
    """energy: kinetic energy (log axis over the data's positive range), coordination number and the
    largest overlap against time."""
    h = run.history
    t = column(h, "time_s")
    ke = column(h, "kinetic_energy_j")
    fig, axes = figure(3, 1, figsize=(7, 8), sharex=True)
    positive = ke > 0  # exact zeros (a sample at rest before it is loaded) have no place on a log axis
    axes[0].semilogy(t[positive], ke[positive], color="C0")
    limits = log_limits(ke)
    if limits:
        axes[0].set_ylim(*limits)
    axes[0].set_ylabel("kinetic energy (J)")
    axes[1].plot(t, column(h, "coordination_number"), color="C1")
    axes[1].set_ylabel("coordination number (-)")
    axes[2].plot(t, 100.0 * column(h, "max_overlap_ratio"), color="C2")
    axes[2].set_ylabel("largest overlap / size (%)")
    axes[2].set_xlabel("time (s)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[0].set_title(title_of(run))
    return fig


def box_stress_strain(run):
    """stress_strain: the boundary stresses against axial strain (box compression)."""
    h = run.history
    ea = 100.0 * column(h, "axial_strain")
    fig, ax = figure(figsize=(7, 4.5))
    ax.plot(ea, column(h, "syy_pa") / 1e6, label="axial (top/bottom walls)")
    ax.plot(ea, column(h, "sxx_pa") / 1e6, label="lateral (side walls)")
    ax.set_xlabel("axial strain (%)")
    ax.set_ylabel("boundary stress (MPa, compression +)")
    ax.set_title(title_of(run))
    ax.grid(True, alpha=0.3)
    ax.legend()
    return fig


def draw(run, out, fmt="png"):
    """Every figure that applies to the run into folder `out`; returns the paths written."""
    written = []
    h = run.history
    if h is not None and has_data(column(h, "time_s")):
        written.append(save(energy(run), out, "energy." + fmt))
    if biaxial.is_biaxial(run):
        written += _draw_biaxial(run, out, fmt)
        return written
    if h is not None and has_data(column(h, "axial_strain")):
        written.append(save(box_stress_strain(run), out, "stress_strain." + fmt))
    if run.snapshots or run.particles is not None:
        written.append(save(assembly.final_picture(run), out, "assembly_final." + fmt))
    return written


def _draw_biaxial(run, out, fmt):
    written = []
    h = run.history
    if not has_data(column(h, "axial_strain")[biaxial.shear_rows(h)]):
        print("talus plot: no axial strain in the shear stage; strain curves skipped", file=sys.stderr)
    else:
        for name, draw_one in (("biaxial_stress_strain", biaxial.response),
                               ("biaxial_stress_ratio", biaxial.stress_ratio),
                               ("biaxial_volumetric_breakage", biaxial.volumetric_breakage)):
            written.append(save(draw_one(run), out, "{}.{}".format(name, fmt)))
    written.append(save(biaxial.paths(run), out, "biaxial_paths." + fmt))
    if run.psd_initial is not None or run.psd_final is not None:
        written.append(save(biaxial.grading(run), out, "grading." + fmt))
    if not run.snapshots:
        print("talus plot: no vtk/series.pvd; assembly pictures and shear.gif skipped", file=sys.stderr)
        return written
    for moment, (snapshot, title) in assembly.chosen_snapshots(run).items():
        if snapshot is not None:
            written.append(save(assembly.picture(run, snapshot, title), out,
                                "assembly_{}.{}".format(moment, fmt)))
    if shear_bands.has_fields(run):
        for name, draw_one in (("shear_trajectories", shear_bands.trajectories),
                               ("shear_nonaffine", shear_bands.nonaffine_map),
                               ("shear_rotation", shear_bands.rotation_map),
                               ("shear_strain", shear_bands.strain_map)):
            written.append(save(draw_one(run), out, "{}.{}".format(name, fmt)))
    else:
        print("talus plot: the snapshots hold no displacement field; shear-band figures skipped", file=sys.stderr)
    gif = os.path.join(out, "shear.gif")
    if assembly.animation(run, gif):
        written.append(gif)
    return written
