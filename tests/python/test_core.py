"""talus._core, the compiled part of the package: importable from the build tree's copy for Debian's
python3, of the same version as the talus program, and running cases in-process through the program's
own runner: the files of `talus.run` equal those of `talus run` byte for byte (summary.json key by key
but for the wall time and thread count), errors carry the program's text, the progress callback sees
the run advance and can stop it."""
import json
import math
import os
import subprocess

import pytest

import talus
from conftest import DEMO_SETS, EXAMPLES, TALUS, demo  # noqa: F401 (demo: the CLI's run, a fixture)
from conftest import talus as talus_cli
from core_module import require_core

DEMO = os.path.join(EXAMPLES, "demo.toml")
SAME_BYTES = ("history.csv", "breaks.csv", "particles_final.csv", "psd_initial.csv", "psd_final.csv",
              "config.resolved.toml", "vtk/snapshots.csv", "vtk/particles_peak.vtp")
NOT_COMPARED = ("wall_time_s", "threads")  # of the machine, not of the run


def cli_error(*args):
    """The message of a talus command that fails: its stderr line after "talus: error: ", and its status."""
    r = subprocess.run([TALUS, *args], capture_output=True, text=True)
    lines = [line for line in r.stderr.splitlines() if line.startswith("talus: error: ")]
    assert r.returncode != 0 and len(lines) == 1, r.stderr
    return lines[0][len("talus: error: "):], r.returncode


def demo_set():
    return dict(s.split("=", 1) for s in DEMO_SETS)


def test_core_is_built_beside_the_package():
    require_core()
    assert os.path.dirname(talus._core.__file__) == os.path.dirname(talus.__file__)


def test_core_version_is_the_program_version():
    require_core()
    assert talus_cli("--version").stdout.strip() == "talus " + talus._core.version


@pytest.fixture(scope="module")
def in_process(tmp_path_factory):
    """The demo case of conftest.DEMO_SETS run by talus.run, and the calls of its progress callback."""
    require_core()
    calls = []
    out = tmp_path_factory.mktemp("in_process") / "run"
    run = talus.run(DEMO, set=demo_set(), out=out, progress=lambda *a: calls.append(a))
    return run, calls


def test_run_writes_the_files_of_the_program(in_process, demo):  # noqa: F811
    run, _ = in_process
    for name in SAME_BYTES:
        with open(os.path.join(demo, name), "rb") as a, open(os.path.join(run.folder, name), "rb") as b:
            assert a.read() == b.read(), name
    with open(os.path.join(demo, "summary.json")) as f:
        cli = json.load(f)
    assert set(run.summary) == set(cli)
    for key, value in cli.items():
        if key not in NOT_COMPARED:
            assert run.summary[key] == value, key
    assert run.summary["status"] == "completed"


def test_progress_is_called_as_the_run_advances(in_process):
    run, calls = in_process
    assert len(calls) >= 2
    steps = [c[1] for c in calls]
    assert steps == sorted(steps) and steps[0] < steps[-1]
    assert steps[-1] == run.summary["steps"]  # the last call is at the end of the run
    stages = set(run.history["stage"])
    for stage, step, strain, n_particles, n_breaks in calls:
        assert stage in stages and isinstance(step, int)
        assert n_particles == run.summary["n_particles_final"] and n_breaks == 0
        assert math.isnan(strain) if stage != "shear" else 0.0 <= strain <= 0.041
    assert calls[-1][0] == "shear" and calls[-1][2] == pytest.approx(0.04, abs=1e-3)


def test_bad_keys_raise_the_program_message(tmp_path):
    require_core()
    message, status = cli_error("run", DEMO, "--set", "sample.n_particle=60", "--out", str(tmp_path / "a"))
    with pytest.raises(talus.InputError) as e:
        talus.run(DEMO, set={"sample.n_particle": 60}, out=tmp_path / "b")
    assert status == 2 and str(e.value) == message and "sample.n_particle" in message
    bad = tmp_path / "bad.toml"
    bad.write_text('[sample]\nseed = 1\nn_particle = 60\n')
    message, status = cli_error("run", str(bad), "--out", str(tmp_path / "c"))
    with pytest.raises(ValueError) as e:  # talus.InputError is a ValueError
        talus.run(bad, out=tmp_path / "d")
    assert isinstance(e.value, talus.InputError) and str(e.value) == message
    assert message.startswith(str(bad) + ":3: sample.n_particle: unknown key")
    assert not (tmp_path / "b").exists() and not (tmp_path / "d").exists()


def test_a_folder_with_results_is_kept_unless_forced(in_process):
    run, _ = in_process
    message, status = cli_error("run", DEMO, "--out", run.folder)
    with pytest.raises(talus.InputError) as e:
        talus.run(DEMO, out=run.folder)
    assert str(e.value) == message


def test_an_exception_in_progress_stops_the_run(tmp_path):
    require_core()

    def stop(*_):
        raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        talus.run(DEMO, set=demo_set(), out=tmp_path / "run", progress=stop)
    with open(tmp_path / "run" / "summary.json") as f:
        summary = json.load(f)
    assert summary["status"] == "interrupted" and summary["steps"] <= 1


def test_fea_writes_the_files_of_the_program(tmp_path):
    require_core()
    spec = os.path.join(EXAMPLES, "fea", "brazilian.toml")
    talus_cli("fea", spec, "--out", str(tmp_path / "cli"), "--quiet")
    run = talus.fea(spec, out=tmp_path / "py")
    for name in ("result.json", "elements.csv", "mesh.vtu"):
        with open(tmp_path / "cli" / name, "rb") as a, open(os.path.join(run.folder, name), "rb") as b:
            assert a.read() == b.read(), name
    assert run.result == json.loads((tmp_path / "cli" / "result.json").read_text())


def test_sweep_errors_carry_the_program_message(tmp_path):
    bad = tmp_path / "bad_sweep.toml"
    bad.write_text('base = "{}"\n[vary]\n"sample.n_particle" = [1, 2]\n'.format(DEMO))
    message, status = cli_error("sweep", str(bad), "--out", str(tmp_path / "a"))
    with pytest.raises(talus.InputError) as e:
        talus.sweep(bad, out=tmp_path / "b")
    assert status == 2 and str(e.value) == message


def test_a_config_dict_runs_the_same_case(in_process, tmp_path):
    """The resolved config of a run (SI, every key), given back as a dict, gives the same files."""
    run, _ = in_process
    again = talus.run(run.config, out=tmp_path / "again")
    for name in ("history.csv", "breaks.csv", "particles_final.csv", "config.resolved.toml"):
        with open(os.path.join(run.folder, name), "rb") as a, open(os.path.join(again.folder, name), "rb") as b:
            assert a.read() == b.read(), name


CTRL_C = """
import json, os, signal, sys, time
import talus
calls = []
def progress(*args):
    calls.append(args)
    if len(calls) == 2:
        os.kill(os.getpid(), signal.SIGINT)  # as Ctrl-C does
try:
    talus.run(sys.argv[1], set={"sample.n_particles": 60}, out=sys.argv[2], progress=progress)
except KeyboardInterrupt:
    seen = {"calls": len(calls), "summary": json.load(open(os.path.join(sys.argv[2], "summary.json")))}
    try:  # Python's own Ctrl-C handling is left in place by the run: the next SIGINT raises again
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(5)
    except KeyboardInterrupt:
        seen["python_handler_kept"] = True
    print(json.dumps(seen))
"""


def test_ctrl_c_stops_the_run_with_its_checkpoint(tmp_path):
    require_core()
    out = tmp_path / "run"
    r = subprocess.run(["/usr/bin/python3", "-c", CTRL_C, DEMO, str(out)], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout, r.stderr
    seen = json.loads(r.stdout)
    assert seen["calls"] == 2  # no callback after the interrupt
    assert seen["summary"]["status"] == "interrupted" and seen["summary"]["steps"] > 0
    assert (out / "checkpoint" / "state.bin").exists()
    assert seen.get("python_handler_kept")
