"""A cyclic compression of crushable ballast, scripted with talus.Simulation (docs/python.md).

The sample of examples/crush_box.toml, of a weak rock (σc = 40 MPa), is compacted isotropically to
σ3 = 1 MPa by the four walls without breakage; then, with the side walls held at σ3 by their servos and
the bottom wall fixed, the top wall is pushed down at a constant speed until its stress reaches σ1,max =
1.8 MPa, and drawn back until it falls to σ3: one load cycle. The permanent axial strain (at the end of
each cycle) and the breakage events grow with the number of cycles; the figure shows both.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/cyclic_ballast.py [--small] [--out DIR]

--small: 40 particles and 3 cycles (a few seconds, for the tests); otherwise 100 particles and 10 cycles.
Writes DIR/cyclic_ballast.png and DIR/cyclic_ballast.csv (default out/cyclic_ballast)."""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import talus  # noqa: E402
from talus.simulation import LEFT, RIGHT, TOP  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SIGMA_3 = 1e6      # Pa
SIGMA_1_MAX = 1.8e6  # Pa (the small sample peaks at about 2.1 MPa)
STRAIN_RATE = 2.0  # 1/s, of the top wall's speed over the box's height
BLOCK = 20         # steps between two looks at the top wall's stress


def half_cycle(sim, speed, done):
    """Moves the top wall at `speed` (m/s, positive down) until done(stress) holds; returns the steps."""
    sim.set_wall_velocity(TOP, speed)
    start = sim.step_count
    while not done(sim.wall_stress(TOP)):
        sim.step(BLOCK)
        if sim.step_count - start > 200_000:
            raise talus.RunError("the top wall did not reach its stress")
    return sim.step_count - start


def cyclic_test(n_particles, n_cycles):
    sim = talus.Simulation(os.path.join(ROOT, "examples", "crush_box.toml"),
                           set={"sample.n_particles": n_particles, "rock.sigma_c": "40 MPa",
                                "breakage.check_every": 5})
    sim.breakage = False
    sim.compact(SIGMA_3, max_speed=2.5 * sim.width)
    sim.reset_axial_strain()
    sim.breakage = True
    for wall in (LEFT, RIGHT):
        sim.set_wall_servo(wall, SIGMA_3, max_speed=2.5 * sim.width)
    rows = []
    speed = STRAIN_RATE * sim.height
    for cycle in range(1, n_cycles + 1):
        half_cycle(sim, speed, lambda s: s >= SIGMA_1_MAX)
        peak_strain = sim.axial_strain
        half_cycle(sim, -speed, lambda s: s <= SIGMA_3)
        rows.append((cycle, peak_strain, sim.axial_strain, len(sim.breaks), len(sim.ids)))
    return rows


def figure(rows, title):
    cycles = [r[0] for r in rows]
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.5))
    a.plot(cycles, [100 * r[2] for r in rows], "o-", label="permanent (at σ3)")
    a.plot(cycles, [100 * r[1] for r in rows], "s--", label="at σ1,max")
    a.set_xlabel("cycle")
    a.set_ylabel("axial strain (%)")
    a.legend()
    b.plot(cycles, [r[3] for r in rows], "o-", color="C3")
    b.set_xlabel("cycle")
    b.set_ylabel("breakage events")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--small", action="store_true", help="40 particles, 3 cycles (a few seconds)")
    p.add_argument("--out", default=os.path.join("out", "cyclic_ballast"))
    a = p.parse_args()
    n_particles, n_cycles = (40, 3) if a.small else (100, 10)
    rows = cyclic_test(n_particles, n_cycles)
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "cyclic_ballast.csv"), "w") as f:
        f.write("cycle,axial_strain_peak,axial_strain_permanent,n_break_events,n_particles\n")
        for r in rows:
            f.write("{},{!r},{!r},{},{}\n".format(*r))
    title = "Cyclic compression, {} particles: σ3 = 1 MPa, σ1 up to 1.8 MPa".format(n_particles)
    figure(rows, title).savefig(os.path.join(a.out, "cyclic_ballast.png"), dpi=100)
    for r in rows:
        print("cycle {}: axial strain {:.3f} % at σ1,max, {:.3f} % permanent; {} breakage events".format(
            r[0], 100 * r[1], 100 * r[2], r[3]))


if __name__ == "__main__":
    main()
