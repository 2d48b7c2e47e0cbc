#!/usr/bin/python3
"""Tests of the biaxial figures of python/plot_case.py and of the readers in python/talus_results.py.

Builds synthetic result folders in a temporary directory (history.csv with the four biaxial stages and a
known sin φ peak, grading curves, particles_final.csv, and vtk/ snapshots written the way
src/io/vtk_writer.cpp writes them), runs plot_case.py on them and checks the figures it writes.

    /usr/bin/python3 tests/python/test_plot_biaxial.py
"""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

PYTHON_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python")
sys.path.insert(0, PYTHON_DIR)
import plot_biaxial  # noqa: E402
import talus_results  # noqa: E402

COLUMNS = ("step,time_s,stage,axial_strain,lateral_strain,volumetric_strain,sxx_pa,syy_pa,sxy_pa,sigma1_pa,"
           "sigma3_pa,p_pa,q_pa,p2d_pa,sin_phi,void_ratio,specific_volume,n_particles,n_broken_original,"
           "breakage_percent,n_break_events,marsal_bg,coordination_number,kinetic_energy_j,max_overlap_ratio,"
           "inertial_number,dt_s,hardin_br").split(",")
PC = 1.0e6          # confining pressure, Pa
DT_ROW = 0.01       # time between history rows, s
SHEAR_ROWS = 40
PEAK_ROW = 14       # index within the shear stage of the largest sin φ
SNAPSHOT_DT = 0.0283  # between history rows: the snapshot nearest the peak comes before it


def fmt(v):
    """A number the way the C++ writers print it (shortest round trip); NaN as an empty cell."""
    return "" if v is None or (isinstance(v, float) and np.isnan(v)) else repr(v)


def shear_row(k, breakage):
    """History values of shear row k: sin φ rises to a peak at PEAK_ROW, then softens."""
    ea = 0.0025 * (k + 1)
    x = (k - PEAK_ROW) / 8.0
    sin_phi = 0.55 * np.exp(-x * x) if k <= PEAK_ROW else 0.55 - 0.1 * (1 - np.exp(-x))
    s1 = PC * (1 + sin_phi) / (1 - sin_phi)
    ev = -0.002 * k if k < 6 else -0.012 + 0.004 * (k - 6)
    row = {"axial_strain": ea, "lateral_strain": -0.5 * ea, "volumetric_strain": ev, "sxx_pa": PC,
           "syy_pa": s1, "sxy_pa": 0.0, "sigma1_pa": s1, "sigma3_pa": PC, "p_pa": (s1 + 2 * PC) / 3,
           "q_pa": s1 - PC, "p2d_pa": (s1 + PC) / 2, "sin_phi": sin_phi, "void_ratio": 0.25 + ev,
           "specific_volume": 1.25 + ev}
    if breakage:
        row.update(breakage_percent=0.5 * k, n_broken_original=k, marsal_bg=0.2 * k, n_break_events=k)
    return row


def history_rows(breakage=True):
    rows = []
    plan = [("compaction", 6), ("relaxation", 3), ("confining", 5), ("shear", SHEAR_ROWS)]
    for stage, n in plan:
        for k in range(n):
            i = len(rows)
            base = {"step": 100 * (i + 1), "time_s": DT_ROW * (i + 1), "stage": stage, "n_particles": 4.0,
                    "coordination_number": 3.0, "kinetic_energy_j": 1e-6 / (i + 1), "max_overlap_ratio": 0.01,
                    "dt_s": 1e-6, "p_pa": PC * (i + 1) / 14, "q_pa": 0.0, "specific_volume": 1.3 - 0.003 * i}
            if stage == "shear":
                base.update(shear_row(k, breakage))
            rows.append(base)
    return rows


def write_history(folder, rows, columns=COLUMNS):
    with open(os.path.join(folder, "history.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([r.get(c, "") if c == "stage" else fmt(r.get(c)) for c in columns])


def square(cx, cy, half):
    return np.array([[cx - half, cy - half], [cx + half, cy - half],
                     [cx + half, cy + half], [cx - half, cy + half]])


def data_array(kind, name, comps, values):
    """An ASCII DataArray laid out as vtk_writer.cpp lays it out: nine values a line."""
    lines = [" ".join(fmt(v) for v in values[k:k + 9]) for k in range(0, len(values), 9)]
    return ('<DataArray type="{}" Name="{}" NumberOfComponents="{}" format="ascii">\n{}\n</DataArray>\n'
            .format(kind, name, comps, "\n".join(lines)))


def vtp_text(points, tag, cells, cell_arrays):
    """A PolyData file: points, one cell block (Polys or Lines) and Int64/Float64 cell arrays."""
    conn = [int(i) for c in cells for i in c]
    offsets = np.cumsum([len(c) for c in cells]).tolist()
    xyz = [float(v) for p in points for v in (p[0], p[1], 0.0)]
    n_lines, n_polys = (len(cells), 0) if tag == "Lines" else (0, len(cells))
    out = ['<?xml version="1.0"?>\n<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" '
           'header_type="UInt64">\n<PolyData>\n',
           '<Piece NumberOfPoints="{}" NumberOfVerts="0" NumberOfLines="{}" NumberOfStrips="0" '
           'NumberOfPolys="{}">\n'.format(len(points), n_lines, n_polys),
           "<Points>\n", data_array("Float64", "Points", 3, xyz), "</Points>\n",
           "<{}>\n".format(tag), data_array("Int64", "connectivity", 1, conn),
           data_array("Int64", "offsets", 1, offsets), "</{}>\n".format(tag), '<CellData Scalars="x">\n']
    for name, (kind, comps, values) in cell_arrays.items():
        out.append(data_array(kind, name, comps, values))
    out.append("</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n")
    return "".join(out)


def snapshot_files(k):
    """Particles and contacts of snapshot k: a column of four grains between two boundary platens."""
    squash = 1.0 - 0.004 * k
    centres = [(0.005, 0.0), (0.005, 0.01 * squash), (0.005, 0.02 * squash), (0.005, 0.03 * squash),
               (0.005, 0.04 * squash), (0.005, -0.0075)]
    polys = [square(x, y, 0.0045) for x, y in centres[:5]] + [square(0.005, 0.0475 * squash, 0.002)]
    gens = [0, 0, int(k > 4), int(k > 8) * 2, 0, 0]
    boundary = [0, 0, 0, 0, 0, 1]
    points = np.concatenate(polys)
    cells = [list(range(4 * i, 4 * i + 4)) for i in range(len(polys))]
    stress = [float(v) for i in range(len(polys)) for v in (1e6, 2e6 + k, 0.0)]
    particles = vtp_text(points, "Polys", cells, {
        "id": ("Int64", 1, list(range(len(polys)))), "generation": ("Int64", 1, gens),
        "broken": ("Int64", 1, [int(g > 0) for g in gens]), "boundary": ("Int64", 1, boundary),
        "stress": ("Float64", 3, stress), "mean_stress": ("Float64", 1, [1.5e6] * len(polys))})
    ends = [(centres[i], centres[i + 1]) for i in range(4)]
    contacts = vtp_text([p for e in ends for p in e], "Lines", [[2 * i, 2 * i + 1] for i in range(4)], {
        "normal_force_n": ("Float64", 1, [10.0 + k, 5.0, 20.0, 0.5]),
        "tangential_force_n": ("Float64", 1, [1.0, 0.5, 2.0, 0.0]),
        "wall_contact": ("Int64", 1, [0, 0, 0, 0])})
    return particles, contacts


def write_vtk(folder, times):
    vtk = os.path.join(folder, "vtk")
    os.makedirs(vtk)
    pvd = ['<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n<Collection>\n']
    for k, t in enumerate(times):
        particles, contacts = snapshot_files(k)
        names = ("particles_{:06d}.vtp".format(k), "contacts_{:06d}.vtp".format(k))
        for name, text in zip(names, (particles, contacts)):
            with open(os.path.join(vtk, name), "w") as f:
                f.write(text)
        pvd.append('<DataSet timestep="{}" part="0" file="{}"/>\n'.format(fmt(t), names[0]))
        pvd.append('<DataSet timestep="{}" part="1" file="{}"/>\n'.format(fmt(t), names[1]))
    pvd.append("</Collection>\n</VTKFile>\n")
    with open(os.path.join(vtk, "series.pvd"), "w") as f:
        f.write("".join(pvd))


def write_case(folder, breakage=True):
    rows = history_rows(breakage)
    write_history(folder, rows)
    with open(os.path.join(folder, "summary.json"), "w") as f:
        f.write('{"case": "synthetic", "seed": 1, "status": "completed", '
                '"confining_pressure_pa": 1000000.0}\n')
    for name, passing in (("psd_initial.csv", [0, 0, 10, 60, 100]), ("psd_final.csv", [0, 5, 25, 75, 100])):
        with open(os.path.join(folder, name), "w") as f:
            f.write("sieve_size_m,percent_passing\n")
            for size, pp in zip([0.0, 0.001, 0.002, 0.005, 0.01], passing):
                f.write("{},{}\n".format(fmt(size), fmt(float(pp))))
    with open(os.path.join(folder, "particles_final.csv"), "w") as f:
        f.write("id,parent_id,generation,x,y,angle,area_m2,min_feret_m,n_vertices,vertices\n")
        for i in range(3):
            xy = square(0.01 * i, 0.0, 0.004)
            vertices = " ".join(fmt(v) for v in xy.ravel())
            f.write("{},-1,0,{},0,0,6.4e-05,0.008,4,{}\n".format(i, 0.01 * i, vertices))
    times = [SNAPSHOT_DT * (k + 1) for k in range(int(rows[-1]["time_s"] / SNAPSHOT_DT))]
    write_vtk(folder, times)
    return rows, times


def run_plot(folder, fmt_name="png"):
    script = os.path.join(PYTHON_DIR, "plot_case.py")
    return subprocess.run([sys.executable, script, folder, "--format", fmt_name],
                          capture_output=True, text=True)


class BiaxialFigures(unittest.TestCase):
    EXPECTED = ["biaxial_stress_strain.png", "biaxial_volumetric_breakage.png", "biaxial_paths.png",
                "grading.png", "assembly_start.png", "assembly_peak.png", "assembly_end.png", "shear.gif",
                "energy.png"]

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.folder = cls.tmp.name
        cls.rows, cls.times = write_case(cls.folder)
        cls.result = run_plot(cls.folder)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_exit_status(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)

    def test_figures_exist(self):
        for name in self.EXPECTED:
            path = os.path.join(self.folder, "figures", name)
            self.assertTrue(os.path.isfile(path), name)
            self.assertGreater(os.path.getsize(path), 0, name)

    def test_box_figures_not_drawn(self):
        self.assertFalse(os.path.exists(os.path.join(self.folder, "figures", "stress_strain.png")))

    def test_gif_has_frames(self):
        from PIL import Image  # only this check needs PIL, which matplotlib uses to write GIFs
        with Image.open(os.path.join(self.folder, "figures", "shear.gif")) as im:
            self.assertGreater(getattr(im, "n_frames", 1), 1)
            self.assertLessEqual(im.n_frames, plot_biaxial.MAX_GIF_FRAMES)

    def test_peak_snapshot_is_nearest_to_peak_time(self):
        h = talus_results.read_history(self.folder)
        series = talus_results.read_series(self.folder)
        shear_start = len(self.rows) - SHEAR_ROWS
        t_peak = self.rows[shear_start + PEAK_ROW]["time_s"]
        self.assertAlmostEqual(plot_biaxial.moments(h)["peak"], t_peak)
        expected = int(np.argmin([abs(t - t_peak) for t in self.times]))
        chosen = plot_biaxial.select_snapshots(series, h)
        self.assertEqual(chosen["peak"], expected)
        self.assertEqual(chosen["end"], len(self.times) - 1)
        t_start = self.rows[shear_start]["time_s"]
        self.assertEqual(chosen["start"], int(np.argmin([abs(t - t_start) for t in self.times])))


class Selection(unittest.TestCase):
    def test_nearest_snapshot(self):
        times = [0.0, 0.1, 0.2, 0.3]
        self.assertEqual(plot_biaxial.nearest_snapshot(times, 0.16), 2)
        self.assertEqual(plot_biaxial.nearest_snapshot(times, 0.14), 1)
        self.assertEqual(plot_biaxial.nearest_snapshot(times, -5.0), 0)
        self.assertEqual(plot_biaxial.nearest_snapshot(times, 9.0), 3)
        self.assertIsNone(plot_biaxial.nearest_snapshot([], 0.1))
        self.assertIsNone(plot_biaxial.nearest_snapshot(times, None))

    def test_animation_frames_bounded(self):
        frames = plot_biaxial.animation_frames(10, 509)
        self.assertLessEqual(len(frames), plot_biaxial.MAX_GIF_FRAMES)
        self.assertEqual((frames[0], frames[-1]), (10, 509))
        self.assertEqual(frames, sorted(set(frames)))
        self.assertEqual(plot_biaxial.animation_frames(3, 7), [3, 4, 5, 6, 7])
        self.assertEqual(plot_biaxial.animation_frames(None, 7), [])


class VtkReader(unittest.TestCase):
    def test_particles_file(self):
        particles, contacts = snapshot_files(0)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "particles_000000.vtp")
            with open(path, "w") as f:
                f.write(particles)
            vtp = talus_results.read_vtp(path)
        self.assertEqual(vtp["points"].shape, (24, 3))
        polys = talus_results.vtp_polygons(vtp)
        self.assertEqual(len(polys), 6)
        self.assertTrue(all(p.shape == (4, 2) for p in polys))
        np.testing.assert_allclose(polys[0], square(0.005, 0.0, 0.0045))
        cd = vtp["cell_data"]
        self.assertEqual(set(cd), {"id", "generation", "broken", "boundary", "stress", "mean_stress"})
        self.assertEqual(cd["stress"].shape, (6, 3))
        np.testing.assert_array_equal(cd["boundary"], [0, 0, 0, 0, 0, 1])

    def test_contacts_file(self):
        _, contacts = snapshot_files(3)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "contacts_000003.vtp")
            with open(path, "w") as f:
                f.write(contacts)
            vtp = talus_results.read_vtp(path)
        segments = talus_results.vtp_segments(vtp)
        self.assertEqual(segments.shape, (4, 2, 2))
        np.testing.assert_allclose(segments[1], [[0.005, 0.01 * 0.988], [0.005, 0.02 * 0.988]])
        np.testing.assert_allclose(vtp["cell_data"]["normal_force_n"], [13.0, 5.0, 20.0, 0.5])
        self.assertEqual(len(talus_results.vtp_polygons(vtp)), 0)

    def test_series(self):
        with tempfile.TemporaryDirectory() as d:
            write_vtk(d, [0.2, 0.1, 0.3])
            series = talus_results.read_series(d)
        self.assertEqual([s["time"] for s in series], [0.1, 0.2, 0.3])
        self.assertTrue(series[0]["particles"].endswith("particles_000001.vtp"))
        self.assertTrue(series[0]["contacts"].endswith("contacts_000001.vtp"))


class OtherCases(unittest.TestCase):
    def test_breakage_off(self):
        """Empty breakage columns: the breakage panels say so instead of failing."""
        with tempfile.TemporaryDirectory() as d:
            write_history(d, history_rows(breakage=False))
            h = talus_results.read_history(d)
            plot_biaxial.plot_response(h, "synthetic", d, "png")
            plot_biaxial.plot_volumetric_breakage(h, "synthetic", d, "png")
            for name in ("biaxial_stress_strain.png", "biaxial_volumetric_breakage.png"):
                self.assertGreater(os.path.getsize(os.path.join(d, name)), 0)

    def test_deposition_history(self):
        """A history without a shear stage keeps the deposition figures and draws no biaxial ones."""
        columns = [c for c in COLUMNS if c != "hardin_br"]
        rows = [{"step": 100 * (i + 1), "time_s": 0.01 * (i + 1), "stage": "deposition", "n_particles": 3.0,
                 "coordination_number": 0.2 * i, "kinetic_energy_j": 1e-3 / (i + 1),
                 "max_overlap_ratio": 0.001, "dt_s": 1e-6} for i in range(10)]
        with tempfile.TemporaryDirectory() as d:
            write_history(d, rows, columns)
            with open(os.path.join(d, "particles_final.csv"), "w") as f:
                f.write("id,parent_id,generation,x,y,angle,area_m2,min_feret_m,n_vertices,vertices\n")
                f.write("0,-1,0,0,0,0,1e-4,0.01,4,-0.005 -0.005 0.005 -0.005 0.005 0.005 -0.005 0.005\n")
            result = run_plot(d, "svg")
            self.assertEqual(result.returncode, 0, result.stderr)
            figures = sorted(os.listdir(os.path.join(d, "figures")))
        self.assertEqual(figures, ["assembly_final.svg", "energy.svg"])


if __name__ == "__main__":
    unittest.main(verbosity=2)
