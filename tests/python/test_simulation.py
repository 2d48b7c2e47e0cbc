"""talus.Simulation, a test scripted step by step: its arrays are copies of the state after the steps
(positions advance by velocity × dt, the walls by their speed, the solid area is kept without breakage,
every break adds one particle), and the two examples of examples/python run at their small size and
draw their figures."""
import csv
import os
import subprocess

import numpy as np
import pytest

import talus
from conftest import EXAMPLES, ROOT
from core_module import require_core
from talus.simulation import BOTTOM, LEFT, RIGHT, TOP

BOX = os.path.join(EXAMPLES, "crush_box.toml")


@pytest.fixture(scope="module")
def compacted():
    require_core()
    sim = talus.Simulation(BOX, set={"sample.n_particles": 40})
    sim.breakage = False
    sim.compact(1e6, 2.5 * sim.width)
    return sim


def test_compaction_puts_every_wall_on_its_stress(compacted):
    for wall in (LEFT, RIGHT, BOTTOM, TOP):
        assert compacted.wall_stress(wall) == pytest.approx(1e6, rel=0.02)


def test_arrays_are_the_state_after_the_steps(compacted):
    sim = compacted
    n, area = len(sim.ids), sim.areas.sum()
    speed = 0.05  # m/s, into the sample
    sim.set_wall_velocity(TOP, speed)
    top, steps = sim.wall_position(TOP)[1], sim.step_count
    sim.step(100)
    x, angle = sim.positions, sim.angles
    sim.step(1)
    # Symplectic Euler: the step's displacement is its new velocity times dt (to the rounding of x).
    assert np.abs(sim.positions - x - sim.velocities * sim.dt).max() < 1e-15
    assert np.abs(sim.angles - angle - sim.angular_velocities * sim.dt).max() < 1e-15
    assert np.abs(sim.positions - x).max() > 0
    assert sim.step_count == steps + 101
    assert top - sim.wall_position(TOP)[1] == pytest.approx(speed * 101 * sim.dt, rel=1e-9)
    assert sim.positions.shape == (n, 2) and sim.areas.sum() == area  # no breakage: the solid is kept
    assert len(sim.breaks) == 0 and (sim.generations == 0).all()
    pairs, fn, f = sim.contact_ids, sim.contact_normal_forces, sim.contact_forces
    assert len(pairs) > n and pairs.shape == (len(fn), 2) and f.shape == (len(fn), 2)
    assert set(pairs.ravel()) <= set(sim.ids) and (pairs[:, 0] < pairs[:, 1]).all()
    assert (fn >= 0).all() and (np.hypot(f[:, 0], f[:, 1]) >= fn * (1 - 1e-12)).all()


def test_arrays_are_copies(compacted):
    p = compacted.positions
    p[:] = 0.0
    assert np.abs(compacted.positions).max() > 0


def test_bad_keys_raise_the_program_message(tmp_path):
    require_core()
    with pytest.raises(talus.InputError) as run_error:
        talus.run(BOX, set={"sample.n_particle": 40}, out=tmp_path / "run")
    with pytest.raises(talus.InputError) as sim_error:
        talus.Simulation(BOX, set={"sample.n_particle": 40})
    assert str(sim_error.value) == str(run_error.value)


def run_example(name, out):
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "examples", "python", name), "--small", "--out",
                        str(out)], capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    with open(out / (os.path.splitext(name)[0] + ".csv")) as f:
        return list(csv.DictReader(f))


def test_cyclic_ballast_draws_strain_and_breakage_against_cycles(tmp_path):
    require_core()
    rows = run_example("cyclic_ballast.py", tmp_path)
    assert [int(r["cycle"]) for r in rows] == [1, 2, 3]
    for r in rows:
        # Each break splits one particle in two.
        assert int(r["n_particles"]) == 40 + int(r["n_break_events"])
        assert 0 < float(r["axial_strain_permanent"]) < float(r["axial_strain_peak"])
    events = [int(r["n_break_events"]) for r in rows]
    assert events == sorted(events) and events[-1] > 0
    assert os.path.getsize(tmp_path / "cyclic_ballast.png") > 10000


def test_stress_path_holds_the_mean_stress(tmp_path):
    require_core()
    rows = run_example("stress_path.py", tmp_path)
    assert len(rows) == 5
    for k, r in enumerate(rows):
        # Both walls within 3 % of s ± t, so s within 3 % of 1 MPa and t within 0.03 MPa of its target.
        assert float(r["s_pa"]) == pytest.approx(1e6, rel=0.03)
        assert float(r["t_pa"]) == pytest.approx(0.28e6 * k / 4, abs=0.03e6)
    strains = [float(r["axial_strain"]) for r in rows]
    assert strains == sorted(strains) and strains[-1] > 0
    assert os.path.getsize(tmp_path / "stress_path.png") > 10000
