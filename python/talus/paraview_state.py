"""Opens a Talus run in ParaView: the particles coloured by generation and the force chains as tubes
whose radius grows with the normal force.

    pvpython paraview_state.py RUN_DIR [--all] [--save STATE.pvsm] [--screenshot FILE.png]
    paraview --script=paraview_state.py     (with TALUS_RUN=RUN_DIR in the environment)

By default it opens vtk/series_shear.pvd (the shear stage; ParaView's time is then the axial strain), or
vtk/series.pvd when the run has no loading stage or with --all (time: the snapshot's number, every stage).
--save writes a ParaView state file to open later with File > Load State; --screenshot renders the last
snapshot into an image. The script lives in the talus Python package (python/talus/, build/python/talus/
in a build tree) and needs only ParaView's own Python.

The part of the script that decides what to open (`plan`) does not import ParaView, so it can be
checked against a run without it.
"""
import os
import sys

# Each series.pvd DataSet's `part`: 0 the particles, 1 the contacts (src/io/vtk_writer.cpp). ParaView's
# PVD reader makes one block per part, in that order.
PARTICLES_BLOCK, CONTACTS_BLOCK = 0, 1
COLOUR_ARRAY = "generation"
FORCE_ARRAY = "normal_force_n"
# Force-chain tubes: radius from TUBE_THIN (the weakest contact) to TUBE_THIN x TUBE_FACTOR (the
# strongest of the snapshot), as fractions of the mean particle size of the case.
TUBE_THIN, TUBE_FACTOR = 0.015, 10.0


def plan(run_dir, all_stages=False):
    """What to open for a run folder: {'series': path of the .pvd, 'time': what its time value is,
    'particles', 'contacts': the first snapshot's two files, 'colour': the cell array the particles are
    coloured by, 'generations': its colour range, 'force': the contacts' array that scales the tubes,
    'tube_radius' (m) and 'tube_factor' of the thinnest tube and the thickest over it}. Raises FileNotFoundError naming the missing file."""
    vtk = os.path.join(run_dir, "vtk")
    loading = sorted(f for f in os.listdir(vtk) if f.startswith("series_") and f.endswith(".pvd")) \
        if os.path.isdir(vtk) else []
    if loading and not all_stages:
        series, time = os.path.join(vtk, loading[0]), "axial strain"
    else:
        series, time = os.path.join(vtk, "series.pvd"), "snapshot number"
    if not os.path.exists(series):
        raise FileNotFoundError("{}: no such file (is {} a talus run folder?)".format(series, run_dir))
    files = _datasets(series)
    if not files:
        raise FileNotFoundError(series + ": lists no snapshot")
    first = {part: os.path.join(vtk, name) for part, name in files[0]}
    return {"series": series, "time": time, "particles": first.get(str(PARTICLES_BLOCK)),
            "contacts": first.get(str(CONTACTS_BLOCK)), "colour": COLOUR_ARRAY, "force": FORCE_ARRAY,
            "tube_radius": TUBE_THIN * _mean_size(run_dir), "tube_factor": TUBE_FACTOR,
            "generations": (0.0, float(max(1, _max_generation(run_dir))))}


def _max_generation(run_dir):
    """The largest generation in particles_final.csv (0 if the file is missing): the colour scale's top,
    so that a run without fragments gets a scale of 0 to 1 rather than ParaView's degenerate one."""
    import csv

    try:
        with open(os.path.join(run_dir, "particles_final.csv"), newline="") as f:
            return max((int(r["generation"]) for r in csv.DictReader(f)), default=0)
    except (OSError, KeyError, ValueError):
        return 0


def _mean_size(run_dir):
    """The mean of the case's sample.d_min and d_max (m, config.resolved.toml), 1 mm if unknown."""
    import tomllib

    try:
        with open(os.path.join(run_dir, "config.resolved.toml"), "rb") as f:
            sample = tomllib.load(f).get("sample", {})
        return 0.5 * (float(sample["d_min"]) + float(sample["d_max"]))
    except (OSError, KeyError, ValueError, tomllib.TOMLDecodeError):
        return 1e-3


def _datasets(pvd):
    """[(part, file), ...] per time value of a .pvd, in its order."""
    import xml.etree.ElementTree as ET

    by_time = {}
    for d in ET.parse(pvd).getroot().iter("DataSet"):
        by_time.setdefault(d.get("timestep"), []).append((d.get("part", "0"), d.get("file")))
    return list(by_time.values())


def _extract(simple, source, block):
    """The one block of a multiblock (ParaView 5.10 and later select by path, earlier by flat index)."""
    e = simple.ExtractBlock(Input=source)
    if hasattr(e, "Selectors"):
        e.Selectors = ["/Root/Block{}".format(block)]
    else:
        e.BlockIndices = [block + 1]
    return e


def build(simple, p):
    """The pipeline and its display in the active view, from a plan; returns the view."""
    reader = simple.PVDReader(FileName=p["series"])
    view = simple.GetActiveViewOrCreate("RenderView")
    particles = _extract(simple, reader, PARTICLES_BLOCK)
    shown = simple.Show(particles, view)
    simple.ColorBy(shown, ("CELLS", p["colour"]))
    shown.SetScalarBarVisibility(view, True)
    lut = simple.GetColorTransferFunction(p["colour"])
    lut.ApplyPreset("Rainbow Uniform", True)
    lut.RescaleTransferFunction(*p["generations"])
    chains = _extract(simple, reader, CONTACTS_BLOCK)
    # Tubes need point data: the cell array onto the lines' end points.
    points = simple.CellDatatoPointData(Input=chains)
    tubes = simple.Tube(Input=points)
    tubes.Scalars = ["POINTS", p["force"]]
    tubes.VaryRadius = "By Scalar"
    tubes.Radius = p["tube_radius"]
    tubes.RadiusFactor = p["tube_factor"]
    t = simple.Show(tubes, view)
    simple.ColorBy(t, None)
    t.AmbientColor = t.DiffuseColor = [0.1, 0.1, 0.1]
    view.InteractionMode = "2D"
    view.ViewTime = reader.TimestepValues[-1] if reader.TimestepValues else 0.0
    simple.ResetCamera(view)
    return view


def main(argv):
    args = list(argv)
    run_dir = os.environ.get("TALUS_RUN")
    save = shot = None
    all_stages = "--all" in args
    args = [a for a in args if a != "--all"]
    for flag in ("--save", "--screenshot"):
        if flag in args:
            k = args.index(flag)
            value = args[k + 1] if k + 1 < len(args) else None
            del args[k:k + 2]
            save, shot = (value, shot) if flag == "--save" else (save, value)
    if args:
        run_dir = args[0]
    if not run_dir:
        print(__doc__, file=sys.stderr)
        return 2
    from paraview import simple

    p = plan(run_dir, all_stages)
    view = build(simple, p)
    print("talus: opened {} (time value: {})".format(p["series"], p["time"]))
    if save:
        simple.SaveState(save)
    if shot:
        simple.SaveScreenshot(shot, view, ImageResolution=[1200, 1200])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
