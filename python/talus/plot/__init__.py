"""The figures of Talus result folders, as matplotlib Figures and as files.

    python3 -m talus.plot DIR [--format png|svg]     # what `talus plot DIR` runs

`draw(DIR, fmt)` writes every figure that applies into DIR/figures/: a sweep folder (sweep.csv), a
`talus fea` folder (result.json), a `talus calibrate` folder (calibration.csv) or a `talus run` folder
(history.csv). The modules' functions each return one Figure for a talus.Run or a talus.Sweep:
talus.plot.case (energy, box compression), talus.plot.biaxial (curves and paths), talus.plot.assembly
(pictures of the snapshots, shear.gif), talus.plot.sweep, talus.plot.calibration, talus.plot.fea.
"""
import os
import sys

from ..results import Run
from ..sweeps import Sweep
from . import case, common

KINDS = (("sweep.csv", "sweep"), ("result.json", "fea"), ("calibration.csv", "calibration"),
         ("history.csv", "run"))


def kind_of(folder):
    """'sweep', 'fea', 'calibration' or 'run' by the file the folder holds, or None."""
    for name, kind in KINDS:
        if os.path.exists(os.path.join(folder, name)):
            return kind
    return None


def draw_sweep(sweep, out, fmt="png"):
    """Every study figure of a talus.Sweep into `out`; returns the paths written."""
    from . import sweep as sw

    skipped = list(sweep.cases.loc[sweep.cases["status"] != "completed", "case"])
    if skipped:
        print("talus plot: not drawn (not completed): " + ", ".join(skipped), file=sys.stderr)
    study = sw.Study(sweep)
    written = []
    if study.configs.empty:
        print("talus plot: no case completed; no figures", file=sys.stderr)
        return written
    n = int(sum(len(c) for c in study.cases.values()))
    written.append(common.save(sw.curves(study, study.groups, "shear stage: every completed case ({})".format(n)),
                               out, "sweep_curves." + fmt))
    written.append(common.save(sw.paths(study), out, "sweep_paths." + fmt))
    if len({p for p in study.pressure.values() if p is not None}) > 1:
        written.append(common.save(sw.phi_max(study), out, "sweep_phi_max." + fmt))
        if sweep.completed()["n_break_events"].fillna(0).gt(0).any():
            written.append(common.save(sw.breakage(study), out, "sweep_breakage." + fmt))
    if sweep.completed()["n_break_events"].fillna(0).gt(0).any():
        written.append(common.save(sw.bg_ratio(study), out, "sweep_bg_ratio." + fmt))
    for p, groups in sw.studies_at_one_pressure(study).items():
        name = "sweep_at_{:g}MPa".format(p / 1e6) if p is not None else "sweep_at_unknown"
        title = "shear stage at {}: the configurations run at it".format(sw._mpa(p))
        written.append(common.save(sw.curves(study, groups, title), out, name + "." + fmt))
    return written


def draw(folder, fmt="png"):
    """Every figure of a result folder into folder/figures/; returns the paths written."""
    kind = kind_of(folder)
    if kind is None:
        raise ValueError("{}: holds no result that talus plot knows (history.csv, result.json, "
                         "calibration.csv or sweep.csv)".format(folder))
    out = os.path.join(folder, "figures")
    os.makedirs(out, exist_ok=True)
    if kind == "sweep":
        return draw_sweep(Sweep(folder), out, fmt)
    if kind == "fea":
        from .fea import fea
        return [common.save(fea(folder), out, "fea." + fmt)]
    run = Run(folder)
    if kind == "calibration":
        from .calibration import calibration
        return [common.save(calibration(run.calibration), out, "calibration." + fmt)]
    return case.draw(run, out, fmt)
