"""Running cases from Python: `talus.run` and `talus.fea` run in this process through the compiled
module talus._core, the code `talus run` and `talus fea` run, and write the same files; `talus.sweep`
starts the talus program (a sweep runs each case as a process of its own). docs/python.md describes them."""
import os
import subprocess

from . import config_text
from .errors import InputError, RunError
from .results import load


def _core():
    from . import _core as core  # the compiled module; ImportError when this copy has none
    return core


def run(config, set=None, out=None, threads=None, force=False, progress=None):
    """Runs a case as `talus run` does and returns its results, `talus.load(out)`.

    config: the path of a case file (str or os.PathLike), or a dict of its tables (as tomllib reads a case
    file, or `talus.load(DIR).config`); set: {"dotted.key": value}, as `--set KEY=VALUE` (a str is read
    as the program reads it, e.g. "120 MPa"); out: the result folder (default out/<case file stem>; needed
    for a dict); threads: OpenMP threads (overrides run.threads); force: overwrite a folder that holds
    results; progress: None or a callable (stage: str, step: int, axial_strain: float (NaN outside the
    loading stage), n_particles: int, n_breaks: int), called every 0.25 s and at the end.

    Raises talus.InputError (a ValueError) for bad input and talus.RunError (a RuntimeError) for a failed
    run, with the program's message; an exception of `progress`, or Ctrl-C, stops the run (its folder
    keeps the interrupted state and its checkpoint) and is raised."""
    overrides = [config_text.set_argument(k, v) for k, v in (set or {}).items()]
    if isinstance(config, dict):
        case_file, text = "", config_text.toml_text(config)
        if out is None:
            raise ValueError("talus.run: a config given as a dict needs out=DIR")
    else:
        case_file, text = os.fspath(config), ""
    folder, _ = _core().run_case(case_file, text, "config", overrides, "" if out is None else os.fspath(out),
                                 int(threads or 0), bool(force), progress)
    return load(folder)


def fea(spec, out=None, force=False):
    """Analyses an FE spec as `talus fea` does and returns its results, `talus.load(out)` (default
    out/<spec file stem>). Raises talus.InputError for a bad spec, with the program's message."""
    folder = _core().run_fea(os.fspath(spec), "" if out is None else os.fspath(out), bool(force))
    return load(folder)


def program():
    """The talus program for the commands that start it: $TALUS_BIN, else the one beside this package (the
    build tree's bin/ for build/python/talus, PREFIX/bin for an installed copy), else `talus` on PATH."""
    if os.environ.get("TALUS_BIN"):
        return os.environ["TALUS_BIN"]
    here = os.path.dirname(os.path.abspath(__file__))
    for up in (("..", ".."), ("..", "..", "..", "..")):
        candidate = os.path.normpath(os.path.join(here, *up, "bin", "talus"))
        if os.access(candidate, os.X_OK):
            return candidate
    return "talus"


def sweep(sweep_file, out=None, jobs=1, threads=None, force=False, quiet=True):
    """Runs a sweep file with `talus sweep` (the talus program of `program()`) and returns
    `talus.load_sweep(out)` (default out/<sweep file stem>). Raises talus.InputError (exit status 2) or
    talus.RunError with the program's message."""
    from .sweeps import load_sweep
    args = [program(), "sweep", os.fspath(sweep_file), "--jobs", str(jobs)]
    folder = os.fspath(out) if out is not None else os.path.join(
        "out", os.path.splitext(os.path.basename(os.fspath(sweep_file)))[0])
    args += ["--out", folder]
    if threads:
        args += ["--threads", str(threads)]
    if force:
        args.append("--force")
    if quiet:
        args.append("--quiet")
    r = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        errors = [line[len("talus: error: "):] for line in r.stderr.splitlines()
                  if line.startswith("talus: error: ")]
        message = errors[0] if errors else r.stderr.strip() or "talus sweep exited with {}".format(r.returncode)
        raise (InputError if r.returncode == 2 else RunError)(message)
    return load_sweep(folder)
