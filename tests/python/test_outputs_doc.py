"""docs/outputs.md lists exactly what the commands write: a biaxial run, a sweep (with a repeated case), two
FE analyses and a calibration are made here, and every column, key and VTK array they write must be in
the page's table for that file, and every one the page lists must be written by one of them (like
tests/io/test_config_doc.cpp for the config keys). The FE-spec and lab-test pages are checked the same way
against the keys their readers (src/io/fea_spec.cpp, src/io/lab_tests.cpp) ask for."""
import csv
import json
import os
import re
import xml.etree.ElementTree as ET

import pytest

from conftest import EXAMPLES, ROOT, talus
from talus import vtk

DOCS = os.path.join(ROOT, "docs")


def doc_tables(name):
    """{### heading: [first backticked cell of each table row under it]} of a docs page."""
    out = {}
    heading = None
    with open(os.path.join(DOCS, name), encoding="utf-8") as f:
        for line in f:
            if line.startswith("#"):
                heading = line.strip().lstrip("#").strip() if line.startswith("### ") else None
                if heading is not None:
                    out.setdefault(heading, [])
            elif heading is not None:
                m = re.match(r"^\| `([^`]+)` \|", line)
                if m:
                    out[heading].append(m.group(1))
    return out


OUTPUTS = doc_tables("outputs.md")


def documented(heading):
    assert heading in OUTPUTS, "docs/outputs.md has no section '### {}'".format(heading)
    return OUTPUTS[heading]


def header(path):
    with open(path, newline="", encoding="utf-8") as f:
        return next(csv.reader(f))


def flatten(value, prefix="", maps=()):
    """Every key path of a JSON value: dicts as `a.b`, lists of objects as `a[].b`; the children of the
    objects whose path is in `maps` (maps keyed by data, e.g. a test type) as `<placeholder>`."""
    out = set()
    if isinstance(value, dict):
        for k, v in value.items():
            placeholder = dict(maps).get(prefix)
            path = (prefix + "." if prefix else "") + (placeholder or k)
            out.add(path)
            out |= flatten(v, path, maps)
    elif isinstance(value, list):
        for v in value:
            if isinstance(v, dict):
                out |= flatten(v, prefix + "[]", maps)
    return out


def same(written, heading, where):
    doc = set(documented(heading))
    written = set(written)
    assert not written - doc, "{} writes {} but docs/outputs.md '{}' does not list them".format(
        where, sorted(written - doc), heading)
    assert not doc - written, "docs/outputs.md '{}' lists {} but {} does not write them".format(
        heading, sorted(doc - written), where)


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory):
    """Two seeds of a tiny biaxial case and a named case that repeats the first (same_configuration_as)."""
    d = tmp_path_factory.mktemp("docsweep")
    f = d / "s.toml"
    f.write_text('base = "{}"\n[set]\n"sample.n_particles" = 60\n"test.axial_strain_max" = 0.005\n'
                 '"output.vtk_every" = 0\n[vary]\n"sample.seed" = [1, 2]\n'
                 '[[case]]\nname = "again"\nset = {{ "sample.seed" = 1 }}\n'.format(
                     os.path.join(EXAMPLES, "demo.toml")))
    talus("sweep", str(f), "--out", str(d / "out"), "--jobs", "2", "--quiet")
    return str(d / "out")


@pytest.fixture(scope="module")
def fea_dirs(tmp_path_factory):
    d = tmp_path_factory.mktemp("docfea")
    out = []
    for spec in ("beam", "particle_paper"):
        talus("fea", os.path.join(EXAMPLES, "fea", spec + ".toml"), "--out", str(d / spec), "--quiet")
        out.append(str(d / spec))
    return out


@pytest.fixture(scope="module")
def calibrate_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("doccal") / "out"
    talus("calibrate", os.path.join(EXAMPLES, "lab_tests.toml"), "--out", str(d), "--no-plot", "--quiet")
    return str(d)


def test_run_csv_files(demo):
    for name, heading in (("history.csv", "`history.csv`"), ("breaks.csv", "`breaks.csv`"),
                          ("particles_final.csv", "`particles_final.csv`"),
                          ("vtk/snapshots.csv", "`vtk/snapshots.csv`")):
        same(header(os.path.join(demo, name)), heading, name)
    for name in ("psd_initial.csv", "psd_final.csv"):
        same(header(os.path.join(demo, name)), "`psd_initial.csv`, `psd_final.csv`", name)


def test_run_summary_and_peak(demo, sweep_dir):
    with open(os.path.join(demo, "summary.json"), encoding="utf-8") as f:
        keys = set(json.load(f))
    with open(os.path.join(sweep_dir, "again", "summary.json"), encoding="utf-8") as f:
        repeat = json.load(f)
    assert repeat["same_configuration_as"] == "seed=1"
    same(keys | set(repeat), "`summary.json` of a run", "a biaxial run and a sweep's repeated case")
    with open(os.path.join(demo, "vtk", "peak.json"), encoding="utf-8") as f:
        same(json.load(f), "`vtk/particles_peak.vtp`, `vtk/contacts_peak.vtp`, `vtk/peak.json`", "peak.json")


def test_vtk_arrays(demo):
    shear = os.path.join(demo, "vtk", "particles_peak.vtp")
    p = vtk.PolyData(shear)
    same(set(p.cell_data) | set(p.field_data), "`vtk/particles_NNNNNN.vtp`", "particles_peak.vtp")
    first = vtk.PolyData(os.path.join(demo, "vtk", "particles_000000.vtp"))
    assert set(first.cell_data) == set(p.cell_data)
    c = vtk.PolyData(os.path.join(demo, "vtk", "contacts_peak.vtp"))
    same(c.cell_data, "`vtk/contacts_NNNNNN.vtp`", "contacts_peak.vtp")
    assert set(c.field_data) == set(p.field_data)


def test_every_file_of_a_run_is_on_the_page(demo):
    with open(os.path.join(DOCS, "outputs.md"), encoding="utf-8") as f:
        names = set(re.findall(r"`([^`]+)`", f.read()))
    for folder, _, files in os.walk(demo):
        rel = os.path.relpath(folder, demo)
        if rel.split(os.sep)[0] in ("figures", "checkpoint"):
            continue
        for name in files:
            path = name if rel == "." else rel + "/" + name
            generic = re.sub(r"_\d{6}\.", "_NNNNNN.", re.sub(r"series_[a-z]+\.pvd", "series_STAGE.pvd", path))
            assert path in names or generic in names, path + " is not named in docs/outputs.md"


def test_sweep_tables(sweep_dir):
    cols = header(os.path.join(sweep_dir, "sweep.csv"))
    doc = documented("`sweep.csv`")
    keys = [c for c in cols if "." in c]
    assert keys == ["sample.n_particles", "test.axial_strain_max", "output.vtk_every", "sample.seed"]
    same([c if c not in keys else "<key>" for c in cols], "`sweep.csv`", "sweep.csv")
    figures = [c for c in doc if c not in ("case", "status", "<key>", "wall_time_s")]
    expanded = []
    for c in header(os.path.join(sweep_dir, "sweep_aggregate.csv")):
        if "." in c:
            assert c != "sample.seed"
            expanded.append("<key>")
            continue
        stem = next((f for f in figures if c.startswith(f + "_")), None)
        expanded.append("<figure>" + c[len(stem):] if stem else c)
    same(expanded, "`sweep_aggregate.csv`", "sweep_aggregate.csv")
    # Every figure of sweep.csv but the wall time has its statistics.
    agg = header(os.path.join(sweep_dir, "sweep_aggregate.csv"))
    assert all(f + "_mean" in agg for f in figures)


def test_fea_files(fea_dirs):
    keys = set()
    for d in fea_dirs:
        with open(os.path.join(d, "result.json"), encoding="utf-8") as f:
            keys |= flatten(json.load(f))
    same(keys, "`result.json`", "talus fea (beam, particle_paper)")
    same(header(os.path.join(fea_dirs[0], "elements.csv")), "`elements.csv`", "elements.csv")
    root = ET.parse(os.path.join(fea_dirs[1], "mesh.vtu")).getroot()
    same([a.get("Name") for a in root.find("UnstructuredGrid/Piece/CellData")], "`mesh.vtu`", "mesh.vtu")


def test_calibrate_files(calibrate_dir):
    same(header(os.path.join(calibrate_dir, "calibration.csv")), "`calibration.csv`", "calibration.csv")
    with open(os.path.join(calibrate_dir, "summary.json"), encoding="utf-8") as f:
        s = json.load(f)
    assert set(s["mean_by_type"]) == {"unconfined", "triaxial", "brazilian"}
    same(flatten(s, maps=(("mean_by_type", "<type>"), ("fits", "<fit>"))), "`summary.json` of `talus calibrate`",
         "talus calibrate")
    doc_fits = re.findall(r"`(\w+_vs_\w+)`", open(os.path.join(DOCS, "outputs.md"), encoding="utf-8").read())
    assert set(doc_fits) == set(s["fits"])


# What each reader variable of the spec readers reads (the TomlView it was handed): fea_spec.cpp's and
# lab_tests.cpp's own names for the tables.
TABLE_OF = {"fea_spec.cpp": {"body": "body", "rock": "rock", "fem": "fem", "b": "breakage", "z": "weak_zone",
                             "l": "load", "s": "support"},
            "lab_tests.cpp": {"fem": "fem", "v": "test"}}
READS = r"\b(\w+)\.(?:number|integer|choice|boolean|point|points|string|table)\(\s*\"(\w+)\""


def keys_read(source):
    with open(os.path.join(ROOT, "src", "io", source), encoding="utf-8") as f:
        text = f.read()
    out = set()
    for var, key in re.findall(READS, text):
        if var == "root":
            continue  # top-level tables, documented by their sections
        assert var in TABLE_OF[source], "{}: reader variable {} is not mapped to a table".format(source, var)
        out.add(TABLE_OF[source][var] + "." + key)
    return out


def page_keys(name):
    return {k for rows in doc_tables(name).values() for k in rows} | {
        k for rows in _h2_tables(name).values() for k in rows}


def _h2_tables(name):
    """Table rows under ## headings (the spec pages use them for their tables)."""
    out, heading = {}, None
    with open(os.path.join(DOCS, name), encoding="utf-8") as f:
        for line in f:
            if line.startswith("## "):
                heading = line.strip()
                out.setdefault(heading, [])
            elif heading is not None:
                m = re.match(r"^\| `([^`]+)` \|", line)
                if m:
                    out[heading].append(m.group(1))
    return out


def test_fea_spec_page_lists_the_keys_the_reader_reads():
    read = keys_read("fea_spec.cpp")
    doc = page_keys("fea-spec.md")
    assert read == doc, "read, not documented: {}; documented, not read: {}".format(
        sorted(read - doc), sorted(doc - read))


def test_lab_test_page_lists_the_keys_the_reader_reads():
    read = keys_read("lab_tests.cpp")
    doc = page_keys("lab-tests.md") - {"breakage.*", "rock.*"}
    assert read == doc, "read, not documented: {}; documented, not read: {}".format(
        sorted(read - doc), sorted(doc - read))


def test_docs_link_only_to_files_of_the_repository():
    pages = [os.path.join(DOCS, f) for f in os.listdir(DOCS) if f.endswith(".md")] + [os.path.join(ROOT, "README.md")]
    for page in pages:
        with open(page, encoding="utf-8") as f:
            text = f.read()
        assert "../shared" not in text and "METHOD.md" not in text, page + " points outside the repository"
        for target in re.findall(r"\]\(([^)\s]+)\)", text):
            assert "://" not in target and not target.startswith("/"), "{}: links to {}".format(page, target)
            path = os.path.normpath(os.path.join(os.path.dirname(page), target.split("#")[0]))
            assert path.startswith(ROOT + os.sep) and os.path.exists(path), "{}: {} is not a file of the " \
                "repository".format(page, target)
