"""Small runs for the tests of the Python package, made with the talus program ($TALUS_BIN, set by ctest;
else build/bin/talus of this source tree). ctest makes them once for all test files (prepare_runs.py, a
fixture test) into $TALUS_TEST_RUNS, and each test file works on its own copy; without that folder (pytest
by hand) a test file makes its own."""
import os
import shutil
import subprocess

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TALUS = os.environ.get("TALUS_BIN", os.path.join(ROOT, "build", "bin", "talus"))
EXAMPLES = os.environ.get("TALUS_EXAMPLES", os.path.join(ROOT, "examples"))
PREPARED = os.environ.get("TALUS_TEST_RUNS", "")


def talus(*args):
    """Runs the talus program; fails the test with its output when it exits non-zero."""
    r = subprocess.run([TALUS, *args], capture_output=True, text=True)
    assert r.returncode == 0, "talus {} failed:\n{}{}".format(" ".join(args), r.stdout, r.stderr)
    return r


def run_case(out, example, *sets):
    talus("run", os.path.join(EXAMPLES, example), "--out", str(out), "--quiet",
          *[a for s in sets for a in ("--set", s)])
    return str(out)


# The demo at 60 particles sheared to 4 %: about 1.6 s; a snapshot every 100 steps, about 20 in shear.
DEMO_SETS = ("sample.n_particles=60", "test.axial_strain_max=0.04", "output.vtk_every=100")


def make_demo(out):
    return run_case(out, "demo.toml", *DEMO_SETS)


def prepared_or_made(tmp_path_factory, name, make):
    """A copy of the prepared run `name` when ctest made it (its folder holds a file `done`), else a new one."""
    out = tmp_path_factory.mktemp(name) / "run"
    source = os.path.join(PREPARED, name)
    if PREPARED and os.path.exists(os.path.join(source, "done")):
        shutil.copytree(source, out, ignore=shutil.ignore_patterns("done"))
        return str(out)
    return make(out)


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    return prepared_or_made(tmp_path_factory, "demo", make_demo)


# The same with a weaker rock (σc = 120 MPa) sheared to 3 %: about two dozen breakage events from 1 % on,
# for the figures that mark broken particles (about 6 s).
BREAKING_SETS = ("sample.n_particles=60", "test.axial_strain_max=0.03", "output.vtk_every=100",
                 'rock.sigma_c=120 MPa')


def make_breaking(out):
    return run_case(out, "demo.toml", *BREAKING_SETS)


@pytest.fixture(scope="module")
def breaking(tmp_path_factory):
    return prepared_or_made(tmp_path_factory, "breaking", make_breaking)


def make_study(out):
    """A sweep of two pressures, with and without breakage, three seeds each: 12 cases of the 60-particle
    demo at 2 % strain (about 15 s); the sweep file beside the output folder."""
    sweep = out.parent / "study.toml"
    sweep.write_text('base = "{}"\n[set]\n"sample.n_particles" = 60\n"test.axial_strain_max" = 0.02\n'
                     '"output.vtk_every" = 0\n[vary]\n"test.confining_pressure" = ["1 MPa", "2 MPa"]\n'
                     '"breakage.enabled" = [true, false]\n"sample.seed" = [1, 2, 3]\n'
                     .format(os.path.join(EXAMPLES, "demo.toml")))
    talus("sweep", str(sweep), "--out", str(out), "--jobs", "2", "--quiet")
    return str(out)


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    return prepared_or_made(tmp_path_factory, "study", make_study)
