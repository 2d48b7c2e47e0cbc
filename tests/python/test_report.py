"""`talus report`: one self-contained HTML page, checked as text and in a real browser.

What the browser test proves: Debian's chromium, headless, with its network shut (browser.py), opens the
page from disk; the page runs without a script error; the canvas shows the particles (enough non-white
pixels where the canvas is, and the viewer drew as many polygons as the snapshot's VTK file holds); moving
the slider (a real input event) and opening the page at #snapshot=K change the picture, and both ways give
the same picture of snapshot K; the stress-strain point of a shear snapshot is marked on the curve and none
is for a snapshot before the shear; and the page asked for nothing but itself and its inline data: URLs.
"""
import io
import json
import os
import re
import subprocess

import numpy as np
import pytest
from PIL import Image

import talus
from conftest import TALUS, run_case
import browser

RUN_SETS = ("sample.n_particles=60", "test.axial_strain_max=0.04", "output.vtk_every=2000")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """A 60-particle biaxial run and its report, made by `talus report` (which draws the figures first)."""
    folder = run_case(tmp_path_factory.mktemp("report") / "run", "demo.toml", *RUN_SETS)
    assert not os.path.exists(os.path.join(folder, "figures"))
    r = subprocess.run([TALUS, "report", folder], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return folder, os.path.join(folder, "report.html")


def page_data(text):
    m = re.search(r'<script type="application/json" id="talus-data">(.*?)</script>', text, re.S)
    assert m, "no viewer data in the page"
    return json.loads(m.group(1).replace("<\\/", "</"))


def test_the_page_holds_everything_and_points_nowhere(report):
    folder, path = report
    text = open(path, encoding="utf-8").read()
    # Every src and href is inline data or a place in the page; no address of any scheme anywhere (base64
    # has no ':'), no stylesheet or script file, no request made by script.
    for attr in re.findall(r'\b(?:src|href)\s*=\s*"([^"]*)"', text):
        assert attr.startswith(("data:", "#")), attr
    assert "://" not in text
    for word in ("<link", "<iframe", "@import", "url(", "fetch(", "XMLHttpRequest", "WebSocket", "<script src"):
        assert word not in text, word
    # The figures of talus plot, drawn by the report, all inline.
    pngs = sorted(f for f in os.listdir(os.path.join(folder, "figures")) if f.endswith(".png"))
    assert len(pngs) >= 5
    assert text.count('<img alt="') == len(pngs)
    for name in pngs:
        assert '<img alt="{}" src="data:image/png;base64,'.format(name) in text
    # The summary and the configuration as tables.
    run = talus.load(folder)
    assert "<th>phi_max_deg</th><td class=num>{:.6g}</td>".format(run.summary["phi_max_deg"]) in text
    assert "<th>sample.n_particles</th><td class=num>60</td>" in text
    assert "<th>test.confining_pressure</th><td class=num>2e+06</td>" in text


def test_the_viewer_data_is_the_runs_snapshots(report):
    folder, path = report
    data = page_data(open(path, encoding="utf-8").read())
    run = talus.load(folder)
    snaps = run.snapshots
    assert len(data["snapshots"]) == len(snaps) == data["n_snapshots_in_run"]
    for frame, snap in zip(data["snapshots"], snaps):
        polys = snap.particles().polygons()
        assert len(frame["poly"]) == len(polys) == len(frame["id"])
        # Coordinates back in m within half a grid step.
        x0 = np.array(frame["poly"][0][0:2]) * data["scale"] + np.array(data["origin"])
        assert np.allclose(x0, polys[0][0], atol=0.51 * data["scale"])
        contacts = snap.contacts()
        assert len(frame["force"]) == (len(contacts.segments()) if contacts is not None else 0)
    shear = [f for f in data["snapshots"] if f["stage"] == "shear"]
    assert shear and shear[0]["axial_strain"] == 0.0
    assert shear[-1]["axial_strain"] == pytest.approx(0.04, abs=2e-3)
    curve = data["curve"]
    h = run.history[run.history["stage"] == "shear"]
    assert len(curve["sin_phi"]) == len(h)
    assert max(v for v in curve["sin_phi"] if v is not None) == pytest.approx(h["sin_phi"].max(), rel=1e-5)


def rect(b, element):
    return b.evaluate("(() => {{ const r = document.getElementById('{}').getBoundingClientRect(); "
                      "return {{x: r.left + scrollX, y: r.top + scrollY, width: r.width, height: r.height}}; }})()"
                      .format(element))


def pixels(png):
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)


def marker_pixels(img):
    """Pixels of the current snapshot's marker on the curve (#d0021b), within a small tolerance."""
    return int(np.sum(np.all(np.abs(img - [0xd0, 0x02, 0x1b]) <= 12, axis=2)))


def test_in_a_browser_the_slider_moves_the_picture_and_nothing_is_loaded(report):
    assert browser.available(), "chromium is not installed (make deps installs it)"
    folder, path = report
    data = page_data(open(path, encoding="utf-8").read())
    last = len(data["snapshots"]) - 1
    url = "file://" + os.path.abspath(path)
    with browser.Browser() as b:
        b.open(url + "#snapshot=0")
        assert b.evaluate("window.talusViewer.ready") is True
        assert b.evaluate("window.talusViewer.index") == 0
        canvas, curve = rect(b, "assembly"), rect(b, "curve")
        first = pixels(b.screenshot(canvas))
        first_curve = pixels(b.screenshot(curve))
        assert b.evaluate("window.talusViewer.drawn.particles") == len(data["snapshots"][0]["poly"])
        # The particles cover a good part of the canvas: non-white pixels.
        drawn = np.any(first < 235, axis=2).mean()
        assert drawn > 0.10, "only {:.1%} of the canvas is drawn".format(drawn)
        # A real input event on the slider, to the last snapshot (in shear).
        b.evaluate("(() => { const s = document.getElementById('slider'); s.value = '%d'; "
                   "s.dispatchEvent(new Event('input')); return s.value; })()" % last)
        assert b.evaluate("window.talusViewer.index") == last
        moved = pixels(b.screenshot(canvas))
        moved_curve = pixels(b.screenshot(curve))
        changed = np.any(np.abs(moved - first) > 30, axis=2).mean()
        assert changed > 0.05, "the picture hardly changed: {:.1%} of the pixels".format(changed)
        assert np.any(moved < 235, axis=2).mean() > 0.10
        # The current point on the curve: none before the shear, one (a dot of radius 5.5 px) in shear.
        assert marker_pixels(first_curve) == 0
        assert marker_pixels(moved_curve) > 40
        # The same snapshot through the address (a new load of the page) gives the same picture.
        b.open("about:blank")
        b.open(url + "#snapshot=%d" % last)
        assert b.evaluate("window.talusViewer.index") == last
        again = pixels(b.screenshot(rect(b, "assembly")))
        assert np.any(np.abs(again - moved) > 30, axis=2).mean() < 0.001
        # Every option of the viewer draws without an error.
        b.evaluate("(() => { for (const id of ['chains', 'broken', 'trajectories']) "
                   "document.getElementById(id).click(); const c = document.getElementById('colour'); "
                   "c.value = 'stress'; c.dispatchEvent(new Event('change')); return 1; })()")
        assert b.evaluate("window.talusViewer.drawn.trajectories") == len(data["snapshots"][last]["poly"])
        assert b.evaluate("window.talusViewer.drawn.contacts") == 0
        assert b.errors() == []
        for u in b.requests():
            assert u.startswith(("data:", url)), u


def test_a_sweep_report(study, tmp_path):
    """A sweep folder: its cases and aggregates as tables, its figures inline, each case's summary."""
    out = tmp_path / "study.html"
    r = subprocess.run([TALUS, "report", study, "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    text = out.read_text(encoding="utf-8")
    sweep = talus.load_sweep(study)
    assert "://" not in text
    for name in sweep.cases["case"]:
        assert "<td>{}</td>".format(name) in text
        assert "<summary>{} — completed</summary>".format(name) in text
    assert "Statistics over the seeds (sweep_aggregate.csv)" in text
    for name in sweep.aggregates["configuration"]:
        assert "<td>{}</td>".format(name) in text
    pngs = [f for f in os.listdir(os.path.join(study, "figures")) if f.endswith(".png")]
    assert pngs and text.count('<img alt="') == len(pngs)
    assert 'id="talus-data"' not in text  # no viewer for a sweep


def test_refuses_a_folder_without_results(tmp_path):
    r = subprocess.run([TALUS, "report", str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr == ("talus: error: {}: holds no result that talus report knows (expected a folder with "
                        "history.csv (talus run) or sweep.csv (talus sweep))\n".format(tmp_path))


def test_the_browser_log_catches_a_page_that_loads_an_address(tmp_path):
    """The check above can fail: a page with one image from an address shows that request in the log,
    and the shut network makes it fail."""
    assert browser.available(), "chromium is not installed (make deps installs it)"
    page = tmp_path / "leaky.html"
    page.write_text('<!DOCTYPE html><html><body><img src="http://talus.invalid/x.png"></body></html>')
    with browser.Browser() as b:
        b.open("file://" + str(page))
        assert "http://talus.invalid/x.png" in b.requests()
        assert any(e.startswith("load failed") for e in b.errors())
