"""examples/python/demo.ipynb executed by Debian's nbconvert under /usr/bin/python3 on the demo run of
conftest.py: it must run without an error, print the run's figures and draw its one figure."""
import json
import os
import shutil
import subprocess

import talus
from conftest import ROOT, demo  # noqa: F401 (demo: a fixture)

NOTEBOOK = os.path.join(ROOT, "examples", "python", "demo.ipynb")


def test_the_notebook_runs_and_draws_its_figure(demo, tmp_path):  # noqa: F811
    work = tmp_path / "examples" / "python"  # the notebook finds the repository two folders up
    work.mkdir(parents=True)
    shutil.copy(NOTEBOOK, work / "demo.ipynb")
    # The kernel imports the package these tests import, whatever folder it runs in.
    package = os.path.dirname(os.path.dirname(os.path.abspath(talus.__file__)))
    env = dict(os.environ, PYTHONPATH=package, TALUS_DEMO=demo, IPYTHONDIR=str(tmp_path / "ipython"),
               JUPYTER_RUNTIME_DIR=str(tmp_path / "runtime"), MPLBACKEND="module://matplotlib_inline.backend_inline")
    r = subprocess.run(["/usr/bin/python3", "-m", "nbconvert", "--to", "notebook", "--execute",
                        "--ExecutePreprocessor.timeout=120", "--output", "executed.ipynb",
                        str(work / "demo.ipynb")], capture_output=True, text=True, env=env, cwd=str(work))
    assert r.returncode == 0, r.stderr
    with open(work / "executed.ipynb") as f:
        cells = [c for c in json.load(f)["cells"] if c["cell_type"] == "code"]
    outputs = [o for c in cells for o in c["outputs"]]
    assert not [o for o in outputs if o["output_type"] == "error"]
    text = "".join("".join(o.get("text", "")) for o in outputs if o["output_type"] == "stream")
    with open(os.path.join(demo, "summary.json")) as f:
        summary = json.load(f)
    assert "phi_max = {:.1f} deg".format(summary["phi_max_deg"]) in text
    assert "{} completed 60 particles".format(summary["case"]) in text
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(images) == 1
