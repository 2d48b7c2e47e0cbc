"""One self-contained HTML page of a run or a sweep: its figures, summary and configuration, and for a run
an interactive viewer of the assembly.

    python3 -m talus.report DIR [--out FILE.html]     # what `talus report DIR` runs (default DIR/report.html)

Everything the page shows is inside the file: the figures of `talus plot` (drawn first when DIR/figures/
has none) as data URIs, the tables as HTML, the viewer's data as JSON and its JavaScript
(report_viewer.js, beside this file) inline. The page refers to no other file and no address, so it opens
from a disk, an e-mail or an archive, and loads nothing from the network.
"""
import argparse
import base64
import html
import json
import math
import os
import sys

from .results import Run
from .sweeps import Sweep

HERE = os.path.dirname(os.path.abspath(__file__))
FIGURE_TYPES = {".png": "image/png"}  # the PNGs of talus plot (shear.gif: the viewer shows the same)

STYLE = """
body { font: 15px/1.45 system-ui, sans-serif; margin: 0 auto; max-width: 1180px; padding: 0 18px 40px;
       color: #222; background: #fff; }
h1 { font-size: 1.5em; margin: 18px 0 4px; } h2 { font-size: 1.2em; margin: 28px 0 8px;
     border-bottom: 1px solid #ddd; padding-bottom: 3px; }
.lead { color: #555; margin: 0 0 10px; }
table { border-collapse: collapse; margin: 6px 0 12px; font-size: 0.92em; }
td, th { border: 1px solid #ddd; padding: 3px 8px; text-align: left; vertical-align: top; }
th { background: #f4f4f4; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
.figures { display: flex; flex-wrap: wrap; gap: 14px; }
figure { margin: 0; max-width: 560px; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { font-size: 0.85em; color: #555; }
.wide { overflow-x: auto; max-width: 100%; }
details { margin: 4px 0; } summary { cursor: pointer; }
#viewer { display: flex; flex-wrap: wrap; gap: 16px; align-items: flex-start; }
#viewer canvas { border: 1px solid #ccc; background: #fff; }
#controls { display: flex; flex-wrap: wrap; gap: 6px 16px; align-items: center; margin: 8px 0; }
#controls input[type=range] { width: 420px; }
#status { font-variant-numeric: tabular-nums; color: #333; min-height: 1.4em; }
.legend { font-size: 0.85em; color: #444; }
"""


def _escape_json(obj):
    """JSON for a <script> element: no '</' that could end it early, no NaN (JSON has none)."""
    return json.dumps(obj, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")


def _cell(v):
    """A table cell: numbers right-aligned with up to 6 significant digits, the rest as text."""
    if isinstance(v, bool) or v is None:
        return "<td>{}</td>".format(html.escape(str(v).lower() if isinstance(v, bool) else ""))
    if isinstance(v, (int, float)):
        if isinstance(v, float) and not math.isfinite(v):
            return "<td class=num></td>"
        text = str(v) if isinstance(v, int) else "{:.6g}".format(v)
        return "<td class=num>{}</td>".format(text)
    if isinstance(v, (list, tuple)):
        return "<td>{}</td>".format(html.escape(", ".join(str(x) for x in v)))
    return "<td>{}</td>".format(html.escape(str(v)))


def key_value_table(items):
    rows = "".join("<tr><th>{}</th>{}</tr>".format(html.escape(str(k)), _cell(v)) for k, v in items)
    return "<table>{}</table>".format(rows)


def frame_table(df):
    """A DataFrame as an HTML table (NaN cells empty)."""
    head = "".join("<th>{}</th>".format(html.escape(str(c))) for c in df.columns)
    body = []
    for row in df.itertuples(index=False):
        cells = []
        for v in row:
            if hasattr(v, "item"):
                v = v.item()
            cells.append(_cell(v))
        body.append("<tr>{}</tr>".format("".join(cells)))
    # Wide tables (a sweep's many columns) scroll inside their box rather than widen the page.
    return '<div class="wide"><table><tr>{}</tr>{}</table></div>'.format(head, "".join(body))


def flatten(table, prefix=""):
    """A nested dict (the TOML configuration) as (dotted key, value) pairs."""
    out = []
    for k, v in table.items():
        if isinstance(v, dict):
            out += flatten(v, prefix + k + ".")
        else:
            out.append((prefix + k, v))
    return out


def figures(folder):
    """The figures of DIR/figures/, drawn by talus.plot when there is none yet: [(name, data URI)]."""
    fig_dir = os.path.join(folder, "figures")

    def listed():
        if not os.path.isdir(fig_dir):
            return []
        return sorted(f for f in os.listdir(fig_dir) if os.path.splitext(f)[1].lower() in FIGURE_TYPES)

    if not listed():
        from .plot import draw
        draw(folder, "png")
    # The response first, the pictures of the assembly last; any other figure after those it names.
    first = ["biaxial_stress_strain", "biaxial_stress_ratio", "biaxial_volumetric_breakage", "biaxial_paths",
             "stress_strain", "grading", "energy", "assembly_start", "assembly_peak", "assembly_end"]

    def rank(name):
        stem = os.path.splitext(name)[0]
        return (first.index(stem) if stem in first else len(first), name)

    out = []
    for name in sorted(listed(), key=rank):
        with open(os.path.join(fig_dir, name), "rb") as f:
            data = base64.b64encode(f.read()).decode("ascii")
        out.append((name, "data:{};base64,{}".format(FIGURE_TYPES[os.path.splitext(name)[1].lower()], data)))
    return out


def figures_html(figs):
    if not figs:
        return "<p>No figures.</p>"
    items = "".join('<figure><img alt="{0}" src="{1}"><figcaption>{0}</figcaption></figure>'
                    .format(html.escape(n), u) for n, u in figs)
    return '<div class="figures">{}</div>'.format(items)


def _viewer_html(data):
    if data is None:
        return "<p>No snapshots in vtk/: the run wrote none, so there is no assembly to view.</p>"
    with open(os.path.join(HERE, "report_viewer.js"), encoding="utf-8") as f:
        script = f.read().replace("</", "<\\/")
    n, total = len(data["snapshots"]), data["n_snapshots_in_run"]
    note = "" if n == total else " ({} of the run's {} snapshots, evenly spaced)".format(n, total)
    return """<p class="lead">The assembly at each snapshot{note}: drag the slider (or open the page with
#snapshot=K). Colour by generation (0: an original particle) or by mean stress; force chains are the
contact normal forces, drawn with widths relative to the largest of the snapshot; trajectories are the
particles' centroids over the snapshots of the stage, by id.</p>
<div id="controls">
 <button id="play" type="button">play</button>
 <input id="slider" type="range" min="0" max="{last}" value="0" step="1" aria-label="snapshot">
 <label>colour <select id="colour"><option value="generation">generation</option>
   <option value="stress">mean stress</option><option value="none">none</option></select></label>
 <label><input id="chains" type="checkbox" checked> force chains</label>
 <label><input id="broken" type="checkbox" checked> broken particles</label>
 <label><input id="trajectories" type="checkbox"> trajectories</label>
</div>
<div id="status"></div>
<div id="viewer">
 <canvas id="assembly" width="600" height="600"></canvas>
 <div style="width: 440px"><canvas id="curve" width="440" height="320"></canvas>
  <div id="legend" class="legend"></div></div>
</div>
<script type="application/json" id="talus-data">{data}</script>
<script>{script}</script>""".format(note=note, last=n - 1, data=_escape_json(data), script=script)


def page(title, lead, sections):
    body = "".join("<h2>{}</h2>{}".format(html.escape(h), s) for h, s in sections)
    return """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{t}</title><style>{style}</style></head>
<body><h1>{t}</h1><p class="lead">{lead}</p>{body}</body></html>
""".format(t=html.escape(title), style=STYLE, lead=lead, body=body)


def _run_lead(s):
    parts = ["status <b>{}</b>".format(html.escape(str(s.get("status", "?"))))]
    if "phi_max_deg" in s:
        parts.append("φ<sub>max</sub> = {:.2f}° at ε<sub>a</sub> = {:.2f} %".format(
            s["phi_max_deg"], 100 * s.get("axial_strain_at_phi_max", float("nan"))))
    if "q_max_pa" in s:
        parts.append("q<sub>max</sub> = {:.3g} MPa".format(s["q_max_pa"] / 1e6))
    if "breakage_percent_final" in s:
        parts.append("breakage {:.3g} %".format(s["breakage_percent_final"]))
    if "n_particles_final" in s:
        parts.append("{} → {} particles".format(s.get("n_particles_initial", "?"), s["n_particles_final"]))
    parts.append("talus {}".format(html.escape(str(s.get("talus_version", "?")))))
    return " · ".join(parts)


def run_report(folder):
    from .report_data import viewer_data

    run = Run(folder)
    s = run.summary or {}
    name = s.get("case") or os.path.basename(os.path.normpath(folder))
    sections = [("Assembly", _viewer_html(viewer_data(run))),
                ("Figures", figures_html(figures(folder))),
                ("Summary (summary.json)", key_value_table(s.items()) if s else "<p>No summary.json.</p>"),
                ("Configuration (config.resolved.toml, SI)",
                 key_value_table(flatten(run.config)) if run.config else "<p>No config.resolved.toml.</p>")]
    return page("Talus run: {}".format(name), _run_lead(s), sections)


def sweep_report(folder):
    sweep = Sweep(folder)
    done = int((sweep.cases["status"] == "completed").sum())
    lead = "{} cases, {} completed; the keys varied or set: {}".format(
        len(sweep.cases), done, html.escape(", ".join(sweep.keys) or "none"))
    sections = [("Cases (sweep.csv)", frame_table(sweep.cases))]
    if sweep.aggregates is not None:
        sections.append(("Statistics over the seeds (sweep_aggregate.csv)", frame_table(sweep.aggregates)))
    sections.append(("Figures", figures_html(figures(folder))))
    cases = []
    for name in sweep.cases["case"]:
        run = sweep.runs.get(name)
        s = run.summary if run is not None else {}
        body = key_value_table(s.items()) if s else "<p>No summary.json.</p>"
        cases.append("<details><summary>{} — {}</summary>{}</details>".format(
            html.escape(str(name)), html.escape(str(s.get("status", "no result"))), body))
    sections.append(("Each case's summary", "".join(cases)))
    return page("Talus sweep: {}".format(os.path.basename(os.path.normpath(folder))), lead, sections)


def write_report(folder, out=None):
    """Writes the report of a run or sweep folder to `out` (default folder/report.html); returns its path."""
    folder = os.fspath(folder)
    if os.path.exists(os.path.join(folder, "sweep.csv")):
        text = sweep_report(folder)
    elif os.path.exists(os.path.join(folder, "history.csv")):
        text = run_report(folder)
    else:
        raise ValueError("{}: holds no result that talus report knows (history.csv or sweep.csv)".format(folder))
    out = os.fspath(out) if out else os.path.join(folder, "report.html")
    tmp = os.path.join(os.path.dirname(os.path.abspath(out)), "." + os.path.basename(out) + ".tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, out)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m talus.report",
                                 description="One self-contained HTML page of a talus run or sweep folder.")
    ap.add_argument("folder", help="a folder of talus run or talus sweep")
    ap.add_argument("--out", help="the HTML file to write (default FOLDER/report.html)")
    args = ap.parse_args(argv)
    try:
        path = write_report(args.folder, args.out)
    except (ValueError, FileNotFoundError) as e:
        print("talus report: error: {}".format(e), file=sys.stderr)
        return 2
    print("talus report: {} ({:.1f} MB)".format(path, os.path.getsize(path) / 1e6), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
