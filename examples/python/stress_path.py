"""A stress path that `talus run` does not offer, scripted with talus.Simulation (docs/python.md): shear at
constant mean stress.

The sample of examples/crush_box.toml is compacted isotropically to s = 1 MPa; then the stresses of the
top wall (σ1) and of the side walls (σ3) are set by their servos to s ± t, with t raised in steps and held at
each step until both walls are on target (the bottom wall fixed): the mean stress s = (σ1 + σ3)/2 stays
at 1 MPa while the shear stress t = (σ1 - σ3)/2 grows. The figure shows the path in the s-t plane and the
strains it gives.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/stress_path.py [--small] [--out DIR]

--small: 40 particles and 4 steps of t (a few seconds, for the tests); otherwise 100 particles and 8.
Writes DIR/stress_path.png and DIR/stress_path.csv (default out/stress_path)."""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import talus  # noqa: E402
from talus.simulation import LEFT, RIGHT, TOP  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
MEAN = 1e6       # Pa
T_MAX = 0.28e6   # Pa (the small sample fails near t = 0.33 MPa, sin φ = t/s = 0.33)
TOLERANCE = 0.03  # of the target stress, on each wall
BLOCK = 200      # steps between two looks at the walls


def hold(sim, targets, max_steps=200_000):
    """Servos each wall of `targets` {wall: stress (Pa)} until all are within TOLERANCE; returns the steps."""
    for wall, stress in targets.items():
        sim.set_wall_servo(wall, stress, max_speed=0.5 * sim.width)
    start = sim.step_count
    while any(abs(sim.wall_stress(w) / s - 1.0) > TOLERANCE for w, s in targets.items()):
        sim.step(BLOCK)
        if sim.step_count - start > max_steps:
            raise talus.RunError("the walls did not reach their stresses")
    return sim.step_count - start


def stress_path(n_particles, n_steps):
    sim = talus.Simulation(os.path.join(ROOT, "examples", "crush_box.toml"),
                           set={"sample.n_particles": n_particles, "breakage.check_every": 5})
    sim.breakage = False
    sim.compact(MEAN, max_speed=2.5 * sim.width)
    sim.reset_axial_strain()
    sim.breakage = True
    w0, h0 = sim.width, sim.height
    sim.set_wall_velocity(talus.simulation.BOTTOM, 0.0)
    rows = []
    for k in range(n_steps + 1):
        t = T_MAX * k / n_steps
        steps = hold(sim, {TOP: MEAN + t, LEFT: MEAN - t, RIGHT: MEAN - t})
        s1, s3 = sim.wall_stress(TOP), 0.5 * (sim.wall_stress(LEFT) + sim.wall_stress(RIGHT))
        axial = sim.axial_strain
        lateral = (w0 - sim.width) / w0
        # Volumetric strain, dilation positive: the box's area change.
        volumetric = (sim.width * sim.height - w0 * h0) / (w0 * h0)
        rows.append((0.5 * (s1 + s3), 0.5 * (s1 - s3), axial, lateral, volumetric, steps, len(sim.breaks)))
    return rows


def figure(rows, title):
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.5))
    a.plot([r[0] / 1e6 for r in rows], [r[1] / 1e6 for r in rows], "o-")
    a.set_xlabel("s = (σ1 + σ3)/2 (MPa)")
    a.set_ylabel("t = (σ1 - σ3)/2 (MPa)")
    a.set_xlim(0, 2 * MEAN / 1e6)
    a.set_title("stress path")
    b.plot([100 * r[2] for r in rows], [r[1] / r[0] for r in rows], "o-", label="t/s")
    b.set_xlabel("axial strain (%)")
    b.set_ylabel("t/s")
    c = b.twinx()
    c.plot([100 * r[2] for r in rows], [100 * r[4] for r in rows], "s--", color="C1", label="volumetric")
    c.set_ylabel("volumetric strain (%, dilation +)")
    b.set_title("response")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--small", action="store_true", help="40 particles, 4 steps of t (a few seconds)")
    p.add_argument("--out", default=os.path.join("out", "stress_path"))
    a = p.parse_args()
    n_particles, n_steps = (40, 4) if a.small else (100, 8)
    rows = stress_path(n_particles, n_steps)
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "stress_path.csv"), "w") as f:
        f.write("s_pa,t_pa,axial_strain,lateral_strain,volumetric_strain,steps,n_break_events\n")
        for r in rows:
            f.write(",".join(repr(x) for x in r) + "\n")
    title = "Constant mean stress, {} particles: s = 1 MPa".format(n_particles)
    figure(rows, title).savefig(os.path.join(a.out, "stress_path.png"), dpi=100)
    for r in rows:
        print("s {:.3f} MPa, t {:.3f} MPa: axial strain {:.3f} %, volumetric {:+.3f} %, {} steps".format(
            r[0] / 1e6, r[1] / 1e6, 100 * r[2], 100 * r[4], r[5]))


if __name__ == "__main__":
    main()
