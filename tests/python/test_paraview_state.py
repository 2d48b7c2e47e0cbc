"""The pvpython script (talus/paraview_state.py). ParaView is not installed on the development machine
(Debian's paraview is 440 MB), so its logic is checked without it: it is valid Python that imports without
ParaView, its plan names files the run has and arrays those files hold, and its pipeline is built against
a stand-in for paraview.simple that records what is asked of it. Where pvpython is installed, the last test
renders a run with it."""
import os
import py_compile
import shutil
import subprocess

import pytest

import talus
from talus import paraview_state as pv
from talus import vtk

SCRIPT = pv.__file__


@pytest.fixture(scope="module")
def run(demo):
    return talus.load(demo)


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
    tube = s.made[kinds.index("Tube")]
    assert tube.Scalars == ["POINTS", "normal_force_n"] and tube.VaryRadius == "By Scalar"
    assert tube.Input.kind == "CellDatatoPointData" and tube.Input.Input is blocks[1]
    assert view.InteractionMode == "2D" and view.ViewTime == 0.01


@pytest.mark.skipif(shutil.which("pvpython") is None, reason="ParaView is not installed")
def test_pvpython_renders_the_run(run, tmp_path):
    shot = tmp_path / "run.png"
    r = subprocess.run(["pvpython", SCRIPT, run.folder, "--screenshot", str(shot)], capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    assert shot.stat().st_size > 10000
