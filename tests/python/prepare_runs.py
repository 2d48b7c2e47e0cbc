"""Makes the runs of conftest.py once, into the folder given as the argument (ctest's fixture for the
Python tests), two at a time: each run in a subfolder, marked complete by a file `done` written last."""
import concurrent.futures
import pathlib
import shutil
import sys

import conftest

root = pathlib.Path(sys.argv[1])


def prepare(name, make):
    out = root / name
    shutil.rmtree(out, ignore_errors=True)
    out.parent.mkdir(parents=True, exist_ok=True)
    make(out)
    (out / "done").write_text("")


runs = (("study", conftest.make_study), ("breaking", conftest.make_breaking), ("demo", conftest.make_demo))
with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
    for f in [pool.submit(prepare, name, make) for name, make in runs]:
        f.result()
