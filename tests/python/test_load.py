"""talus.load and talus.load_sweep against the files they read: every DataFrame equals its CSV file (read
here with the csv module), dicts equal their JSON and TOML, snapshots equal the final particles."""
import csv
import json
import math
import os

import numpy as np
import pytest

import talus
from conftest import talus as run_talus


def csv_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def same_cell(text, value):
    if text == "":
        return value is None or (isinstance(value, float) and math.isnan(value))
    try:
        return float(text) == float(value)
    except ValueError:
        return text == str(value)


@pytest.mark.parametrize("name,attr", [("history.csv", "history"), ("breaks.csv", "breaks"),
                                       ("psd_final.csv", "psd_final")])
def test_dataframes_equal_their_csv_files(demo, name, attr):
    rows = csv_rows(os.path.join(demo, name))
    df = getattr(talus.load(demo), attr)
    with open(os.path.join(demo, name)) as f:
        assert list(df.columns) == f.readline().strip().split(",")
    assert len(df) == len(rows)
    if attr == "psd_final":  # sorted by size: compare as sets of rows
        rows = sorted(rows, key=lambda r: float(r["sieve_size_m"]))
    for r, (_, got) in zip(rows, df.iterrows()):
        for k, text in r.items():
            assert same_cell(text, got[k]), (name, k, text, got[k])


def test_history_keeps_columns_it_does_not_know(demo, tmp_path):
    # A newer talus may add columns: they come through, text or numbers.
    with open(os.path.join(demo, "history.csv")) as f:
        lines = f.read().splitlines()
    lines = [lines[0] + ",new_number,new_text"] + [l + ",1.5,x" for l in lines[1:]]
    (tmp_path / "history.csv").write_text("\n".join(lines) + "\n")
    h = talus.load(tmp_path).history
    assert h["new_number"].iloc[-1] == 1.5 and h["new_text"].iloc[0] == "x"
    assert h["stage"].iloc[0] == "compaction" and h["stage"].iloc[-1] == "shear"


def test_particles_vertices_are_arrays_in_metres(demo):
    rows = csv_rows(os.path.join(demo, "particles_final.csv"))
    df = talus.load(demo).particles
    assert len(df) == len(rows)
    for r, v, n in zip(rows, df["vertices"], df["n_vertices"]):
        assert v.shape == (n, 2)
        np.testing.assert_array_equal(v.ravel(), np.array(r["vertices"].split(), dtype=float))


def test_summary_and_config(demo):
    run = talus.load(demo)
    with open(os.path.join(demo, "summary.json")) as f:
        assert run.summary == json.load(f)
    assert run.config["test"]["confining_pressure"] == 2e6  # "2 MPa" resolved to Pa
    assert run.config["sample"]["n_particles"] == 60
    assert run.config["test"]["axial_strain_max"] == 0.04


def test_snapshots_are_arrays_and_the_last_is_the_final_state(demo):
    run = talus.load(demo)
    snaps = run.snapshots
    assert len(snaps) > 5
    times = [s.time_s for s in snaps]
    assert times == sorted(times)
    last = snaps[-1].particles()
    assert last.points.shape[1] == 2
    polys = last.polygons()
    ids = last.cell_data["id"]
    assert len(polys) == len(ids) == len(last.cell_data["generation"])
    assert last.cell_data["stress"].shape == (len(polys), 3)
    # The particles (not the boundary ring) of the last snapshot are those of particles_final.csv.
    final = run.particles.set_index("id")
    inner = [(i, p) for i, p, b in zip(ids, polys, last.cell_data["boundary"]) if b == 0]
    assert {i for i, _ in inner} <= set(final.index)
    for i, p in inner[:10]:
        np.testing.assert_allclose(p, final.loc[i, "vertices"], rtol=0, atol=1e-12)
    c = snaps[-1].contacts()
    seg = c.segments()
    assert seg.shape == (len(c.cell_data["normal_force_n"]), 2, 2)
    assert np.all(c.cell_data["normal_force_n"] >= 0)


def test_a_folder_that_is_not_there():
    with pytest.raises(FileNotFoundError):
        talus.load("/nonexistent/run")
    with pytest.raises(FileNotFoundError):
        talus.load_sweep("/nonexistent/sweep")


def test_load_sweep_cases_aggregates_and_runs(study):
    s = talus.load_sweep(study)
    rows = csv_rows(os.path.join(study, "sweep.csv"))
    assert list(s.cases["case"]) == [r["case"] for r in rows]
    assert s.keys == ["sample.n_particles", "test.axial_strain_max", "output.vtk_every",
                      "test.confining_pressure", "breakage.enabled", "sample.seed"]
    configs = ["confining_pressure={}MPa_enabled={}".format(p, b) for p in (1, 2) for b in ("true", "false")]
    assert list(s.aggregates["configuration"]) == configs
    assert list(s.cases["configuration"]) == [c for c in configs for _ in range(3)]
    assert sorted(s.runs) == sorted(r["case"] for r in rows)
    assert s.runs[rows[0]["case"]].summary["seed"] == 1
    # The aggregates against the cases, computed here: mean, sd and t(0.975, 2) = sqrt(2 .95² / (1 - .95²)).
    t2 = math.sqrt(2 * 0.95 ** 2 / (1 - 0.95 ** 2))
    for config, group in s.cases.groupby("configuration"):
        a = s.aggregates.set_index("configuration").loc[config]
        assert a["n_seeds"] == 3
        phi = group["phi_max_deg"].to_numpy()
        assert a["phi_max_deg_mean"] == pytest.approx(phi.mean(), rel=1e-12)
        assert a["phi_max_deg_sd"] == pytest.approx(phi.std(ddof=1), rel=1e-12)
        assert a["phi_max_deg_ci95_high"] == pytest.approx(phi.mean() + t2 * phi.std(ddof=1) / math.sqrt(3),
                                                           rel=1e-12)

