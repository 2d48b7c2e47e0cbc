"""The snapshots of a run and the ParaView script, on one run of the 60-particle demo.

talus.vtk: the appended zlib encoding read back, the series files' time values, and the motion fields
measured from the start of shear checked against the particles' own centroids (the polygons) and against
particles_final.csv.

talus/paraview_state.py: ParaView is not installed on the development machine (Debian's paraview is
440 MB), so the script's logic is checked without it: it is valid Python that imports without ParaView,
its plan names files the run has and arrays those files hold, and its pipeline is built against a
stand-in for paraview.simple that records what is asked of it. Where pvpython is installed, the last test
renders the run with it."""
import csv
import os
import py_compile
import shutil
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import talus
from talus import paraview_state as pv
from talus import vtk


@pytest.fixture(scope="module")
def run(demo):
    return talus.load(demo)


def pvd_times(path):
    return [float(d.get("timestep")) for d in ET.parse(path).getroot().iter("DataSet") if d.get("part") == "0"]


def test_snapshots_are_binary_appended_and_compressed(run):
    with open(run.snapshots[0].particles_path, "rb") as f:
        data = f.read()
    head = data[:data.index(b"<AppendedData")].decode()
    assert 'compressor="vtkZLibDataCompressor"' in head and 'header_type="UInt64"' in head
    assert 'format="ascii"' not in head and head.count('format="appended"') >= 12
    assert b'<AppendedData encoding="raw">\n_' in data


def test_series_time_values(run):
    folder = os.path.join(run.folder, "vtk")
    with open(os.path.join(folder, "snapshots.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    # series.pvd: the snapshot number, monotone over every stage.
    assert pvd_times(os.path.join(folder, "series.pvd")) == [float(r["snapshot"]) for r in rows]
    # series_shear.pvd: the axial strain of the shear snapshots, rising from 0.
    shear = [float(r["axial_strain"]) for r in rows if r["stage"] == "shear"]
    assert pvd_times(os.path.join(folder, "series_shear.pvd")) == shear
    assert shear[0] == 0.0 and np.all(np.diff(shear) > 0)
    assert {r["stage"] for r in rows} == {"compaction", "relaxation", "confining", "shear"}
    assert all(r["axial_strain"] == "" for r in rows if r["stage"] != "shear")
    steps = [int(r["step"]) for r in rows]
    assert steps == sorted(steps)
    # Each file's field data agrees with the index.
    last = run.snapshots[-1].particles()
    assert last.field_data["step"][0] == steps[-1]
    assert last.field_data["axial_strain"][0] == shear[-1]
    assert "axial_strain" not in run.snapshots[0].particles().field_data


def test_motion_fields_zero_before_shear_and_centroid_differences_in_it(run):
    before = [s for s in run.snapshots if s.stage != "shear"]
    for s in before[::max(1, len(before) // 5)]:
        cd = s.particles().cell_data
        assert not np.any(cd["displacement"]) and not np.any(cd["rotation"])
    shear = [s for s in run.snapshots if s.stage == "shear"]
    start, end = shear[0].particles(), shear[-1].particles()
    assert not np.any(start.cell_data["displacement"])
    assert np.abs(end.cell_data["displacement"]).max() > 1e-4  # the sample shortened by 4 %
    assert not np.any(end.cell_data["displacement"][:, 2])
    # The displacement of a particle there at the start is its centroid's change since. The polygons are
    # those of the step's start, so a centroid is the polygon's plus the step's velocity times dt (the
    # leapfrog's x(n+1) = x(n) + dt v(n+1/2)).
    dt = float(run.history["dt_s"].iloc[-1])

    def centres(p):
        return p.centroids() + dt * p.cell_data["velocity"][:, :2]

    a = dict(zip(start.cell_data["id"], centres(start)))
    b = dict(zip(end.cell_data["id"], zip(centres(end), end.cell_data["displacement"][:, :2])))
    common = [i for i in b if i in a]
    assert len(common) > 40
    for i in common:
        np.testing.assert_allclose(b[i][1], b[i][0] - a[i], rtol=0, atol=1e-12)
    # And in particles_final.csv's terms: final x, y minus the reference, for the free particles.
    final = run.particles.set_index("id")
    for i, d in zip(end.cell_data["id"], end.cell_data["displacement"][:, :2]):
        if i in final.index and i in a:
            np.testing.assert_allclose(final.loc[i, ["x", "y"]].to_numpy(dtype=float) - a[i], d, rtol=0,
                                       atol=1e-12)
    # The ring particles do not rotate; the free ones do.
    rot, bnd = end.cell_data["rotation"], end.cell_data["boundary"].astype(bool)
    assert not np.any(rot[bnd]) and np.abs(rot[~bnd]).max() > 1e-3
    assert end.cell_data["velocity"].shape == (len(rot), 3)


def test_ascii_files_of_older_runs_still_read(tmp_path):
    p = tmp_path / "old.vtp"
    p.write_text('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian">\n'
                 '<PolyData>\n<Piece NumberOfPoints="3" NumberOfPolys="1">\n<Points>\n'
                 '<DataArray type="Float64" Name="Points" NumberOfComponents="3" format="ascii">'
                 '0 0 0 1 0 0 0 1 0</DataArray>\n</Points>\n<Polys>\n'
                 '<DataArray type="Int64" Name="connectivity" format="ascii">0 1 2</DataArray>\n'
                 '<DataArray type="Int64" Name="offsets" format="ascii">3</DataArray>\n</Polys>\n'
                 '<CellData>\n<DataArray type="Int64" Name="id" format="ascii">7</DataArray>\n</CellData>\n'
                 '</Piece>\n</PolyData>\n</VTKFile>\n')
    d = vtk.PolyData(p)
    assert d.cell_data["id"].tolist() == [7]
    np.testing.assert_allclose(d.centroids(), [[1 / 3, 1 / 3]])


SCRIPT = pv.__file__


def test_script_is_valid_python_and_needs_no_paraview_to_import():
    py_compile.compile(SCRIPT, doraise=True)
    assert pv.main([]) == 2  # no run folder: the usage, before ParaView is imported


def test_plan_opens_the_shear_series_and_names_what_the_files_hold(run):
    p = pv.plan(run.folder)
    assert p["series"] == os.path.join(run.folder, "vtk", "series_shear.pvd") and p["time"] == "axial strain"
    particles, contacts = vtk.PolyData(p["particles"]), vtk.PolyData(p["contacts"])
    assert p["colour"] in particles.cell_data and p["force"] in contacts.cell_data
    # The first snapshot of shear is the start of shear.
    assert particles.field_data["axial_strain"][0] == 0.0
    assert p["tube_radius"] == pytest.approx(0.015 * 3e-3) and p["tube_factor"] == 10.0
    whole = pv.plan(run.folder, all_stages=True)
    assert whole["series"].endswith(os.path.join("vtk", "series.pvd")) and whole["time"] == "snapshot number"
    assert os.path.basename(whole["particles"]) == "particles_000000.vtp"


def test_plan_names_a_folder_without_snapshots(tmp_path):
    with pytest.raises(FileNotFoundError, match="series.pvd"):
        pv.plan(str(tmp_path))


class Proxy:
    """A stand-in for a ParaView proxy: any attribute can be set and is recorded."""

    def __init__(self, kind, **kw):
        self.kind = kind
        self.__dict__.update(kw)
        self.TimestepValues = [0.0, 0.01]

    def SetScalarBarVisibility(self, view, on):
        self.scalar_bar = on

    def ApplyPreset(self, name, rescale):
        self.preset = name

    def RescaleTransferFunction(self, lo, hi):
        self.range = (lo, hi)


class Simple:
    """paraview.simple as far as build() uses it, with ParaView 5.10's ExtractBlock (Selectors)."""

    def __init__(self):
        self.made = []
        self.coloured = []

    def _new(self, kind, **kw):
        p = Proxy(kind, **kw)
        if kind == "ExtractBlock":
            p.Selectors = []
        self.made.append(p)
        return p

    def __getattr__(self, kind):
        return lambda **kw: self._new(kind, **kw)

    def GetActiveViewOrCreate(self, kind):
        return self._new(kind)

    def Show(self, source, view):
        return self._new("Display", source=source)

    def ColorBy(self, display, what):
        self.coloured.append((display.source.kind, what))

    def GetColorTransferFunction(self, name):
        return self._new("LUT", name=name)

    def ResetCamera(self, view):
        pass


def test_build_colours_the_particles_by_generation_and_tubes_the_force_chains(run):
    s = Simple()
    p = pv.plan(run.folder)
    view = pv.build(s, p)
    kinds = [m.kind for m in s.made]
    reader = s.made[kinds.index("PVDReader")]
    assert reader.FileName == p["series"]
    blocks = [m for m in s.made if m.kind == "ExtractBlock"]
    assert [b.Selectors for b in blocks] == [["/Root/Block0"], ["/Root/Block1"]]
    assert all(b.Input is reader for b in blocks)
    assert ("ExtractBlock", ("CELLS", "generation")) in s.coloured
    lut = s.made[kinds.index("LUT")]
    assert lut.range == (0.0, float(max(1, run.particles["generation"].max())))
    tube = s.made[kinds.index("Tube")]
    assert tube.Scalars == ["POINTS", "normal_force_n"] and tube.VaryRadius == "By Scalar"
    assert tube.Input.kind == "CellDatatoPointData" and tube.Input.Input is blocks[1]
    assert view.InteractionMode == "2D" and view.ViewTime == 0.01


@pytest.mark.skipif(shutil.which("pvpython") is None or
                    not (os.environ.get("DISPLAY") or shutil.which("xvfb-run")),
                    reason="ParaView (and a display, or xvfb-run) is not installed")
def test_pvpython_renders_the_run(run, tmp_path):
    # ParaView renders through OpenGL on an X display: a virtual one (24-bit, which its GLX needs) when
    # there is none. Under Xvfb, ParaView 5.11's GLX teardown can fail after the picture is saved (exit
    # status 1, "GLXBadContext"), so the test judges the picture, not the exit status.
    shot = tmp_path / "run.png"
    display = [] if os.environ.get("DISPLAY") else ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24"]
    # A virtual display that is not yet accepting connections when ParaView starts ("bad X server
    # connection", seen on a loaded machine) is the environment's failure, not the script's: try again.
    for _ in range(3):
        r = subprocess.run(display + ["pvpython", SCRIPT, run.folder, "--screenshot", str(shot)],
                           capture_output=True, text=True)
        if not display or "bad X server connection" not in r.stderr:
            break
    assert "opened" in r.stdout + r.stderr, r.stderr
    assert r.returncode == 0 or "GLXBadContext" in r.stderr, r.stderr
    assert shot.exists() and shot.stat().st_size > 10000, r.stderr
    from PIL import Image
    pixels = np.asarray(Image.open(shot).convert("RGB")).reshape(-1, 3)
    background = np.median(pixels, axis=0)
    assert (np.abs(pixels - background).sum(axis=1) > 60).mean() > 0.1  # particles and chains drawn
