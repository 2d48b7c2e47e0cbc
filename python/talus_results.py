"""Readers for Talus result folders (history.csv, particles_final.csv, summary.json).

Only numpy and the standard library: run with Debian's /usr/bin/python3.
"""
import csv
import json
import os

import numpy as np


def read_history(folder):
    """history.csv as a dict of column name -> numpy array (empty cells are NaN); 'stage' stays text."""
    with open(os.path.join(folder, "history.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    cols = {}
    if not rows:
        return cols
    for name in rows[0].keys():
        if name == "stage":
            cols[name] = np.array([r[name] for r in rows])
        else:
            cols[name] = np.array([float(r[name]) if r[name] != "" else np.nan for r in rows])
    return cols


def read_particles(folder, name="particles_final.csv"):
    """List of dicts with id, parent_id, generation, area_m2, min_feret_m and 'polygon' (n x 2 array)."""
    out = []
    with open(os.path.join(folder, name), newline="") as f:
        for r in csv.DictReader(f):
            xy = np.array([float(v) for v in r["vertices"].split()]).reshape(-1, 2)
            out.append({
                "id": int(r["id"]),
                "parent_id": int(r["parent_id"]),
                "generation": int(r["generation"]),
                "area_m2": float(r["area_m2"]),
                "min_feret_m": float(r["min_feret_m"]),
                "polygon": xy,
            })
    return out


def read_summary(folder):
    path = os.path.join(folder, "summary.json")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return json.load(f)
