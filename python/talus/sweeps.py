"""The results of a `talus sweep` folder: its cases, the statistics over the seeds of each configuration,
and each case's Run (docs/sweeps.md describes the files)."""
import functools
import os

import pandas as pd

from .results import Run, _csv

SEED_KEY = "sample.seed"


class Sweep:
    """A sweep folder.

    cases: DataFrame of sweep.csv, one row per case in definition order: `case`, `status`, every set or
        varied config key (SI values), the summary figures (`phi_max_deg`, `q_max_pa`, ...), and
        `configuration`, the name of the configuration the case is a seed of (from sweep_aggregate.csv;
        the case's name when that file is absent).
    aggregates: DataFrame of sweep_aggregate.csv, one row per configuration: `configuration`, `n_cases`,
        `n_seeds` (completed cases), the keys but the seed, and per figure F `F_mean`, `F_sd`,
        `F_ci95_low`, `F_ci95_high` (95 % interval of the mean); None when the file is absent.
    keys: the config keys of sweep.csv (its dotted column names), in order.
    runs: dict case name -> Run, for every case whose folder exists.
    """

    def __init__(self, folder):
        self.folder = os.fspath(folder)
        path = os.path.join(self.folder, "sweep.csv")
        if not os.path.exists(path):
            raise FileNotFoundError("talus.load_sweep: {}: no sweep.csv".format(self.folder))
        self.cases = _csv(path, dtype={"case": str, "status": str})
        self.aggregates = _csv(os.path.join(self.folder, "sweep_aggregate.csv"), dtype={"configuration": str})
        # Config keys are dotted ("test.confining_pressure"); summary figures are not.
        self.keys = [c for c in self.cases.columns if "." in c]
        self.cases["configuration"] = self._configurations()

    def _configurations(self):
        """The configuration of each case: the aggregate row with the same keys, the seed aside."""
        if self.aggregates is None:
            return list(self.cases["case"])
        keys = [k for k in self.keys if k != SEED_KEY and k in self.aggregates.columns]
        if not keys:
            return [self.aggregates["configuration"].iloc[0]] * len(self.cases)
        merged = self.cases[keys].merge(self.aggregates[keys + ["configuration"]], on=keys, how="left")
        return list(merged["configuration"])

    @functools.cached_property
    def runs(self):
        out = {}
        for name in self.cases["case"]:
            if os.path.isdir(os.path.join(self.folder, name)):
                out[name] = Run(os.path.join(self.folder, name))
        return out

    def completed(self):
        """The rows of `cases` that completed."""
        return self.cases[self.cases["status"] == "completed"]

    def __repr__(self):
        return "talus.Sweep({!r}, {} cases)".format(self.folder, len(self.cases))


def load_sweep(folder):
    """The results of a `talus sweep` folder as a Sweep."""
    return Sweep(folder)
