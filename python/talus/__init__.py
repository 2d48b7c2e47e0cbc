"""Talus from Python: load the results of runs and sweeps, and draw their figures.

    import talus
    run = talus.load("out/demo")            # a `talus run` folder
    run.history["q_pa"]                      # pandas DataFrames, SI units
    study = talus.load_sweep("out/study")    # a `talus sweep` folder

`python3 -m talus.plot DIR` draws the figures of a folder (what `talus plot DIR` runs). docs/python.md
describes the package, how `import talus` finds it, and every attribute with its unit.

The compiled part (`talus._core`: running cases in-process and scripting a test step by step) is built
by the project's CMake into the build tree's copy of this package; without it, this package reads and
draws results only, and `talus.core_available()` is False.
"""
from .results import Run, Snapshot, load
from .sweep import Sweep, load_sweep

try:  # the compiled core, when the build tree provides it (docs/python.md)
    from . import _core  # noqa: F401
except ImportError:
    _core = None

__all__ = ["Run", "Snapshot", "Sweep", "load", "load_sweep", "core_available"]


def core_available():
    """True when the compiled module talus._core is importable (run cases from Python)."""
    return _core is not None
