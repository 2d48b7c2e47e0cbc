"""Talus from Python: load the results of runs and sweeps, and draw their figures.

    import talus
    run = talus.load("out/demo")            # a `talus run` folder
    run.history["q_pa"]                      # pandas DataFrames, SI units
    study = talus.load_sweep("out/study")    # a `talus sweep` folder
    talus.run("examples/demo.toml", set={"sample.n_particles": 60}, out="out/small")  # in-process

`python3 -m talus.plot DIR` draws the figures of a folder (what `talus plot DIR` runs). docs/python.md
describes the package, how `import talus` finds it, and every attribute with its unit.

The compiled part (`talus._core`: running cases in-process, talus.Simulation) is built by the project's CMake into the
build tree's copy of this package; without it, this package reads and draws results only, and
`talus.core_available()` is False.
"""
from .errors import InputError, RunError
from .results import Run, Snapshot, load
from .running import fea, run, sweep
from .simulation import Simulation
from .sweeps import Sweep, load_sweep

try:  # the compiled core, when the build tree provides it (docs/python.md)
    from . import _core  # noqa: F401
except ImportError:
    _core = None

__all__ = ["InputError", "Run", "RunError", "Simulation", "Snapshot", "Sweep", "core_available", "fea", "load",
           "load_sweep", "run", "sweep"]


def core_available():
    """True when the compiled module talus._core is importable (run cases from Python)."""
    return _core is not None
