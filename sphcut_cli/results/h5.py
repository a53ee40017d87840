"""HDF5 result file, one per case:

/ attrs (version, resolved case, status, …) · /history/time and named histories · /fields/<k>/…
Every dataset carries a `units` attribute. Written under a temporary name, then renamed.
"""
import hashlib
import os
from pathlib import Path

import h5py
import numpy as np

from .. import __version__
from .atomic import temporary_name

FIELD_UNITS = {"x": "m", "y": "m", "vx": "m/s", "vy": "m/s", "rho": "kg/m^3", "p": "Pa",
               "mises": "Pa", "eps_pl": "1", "T": "K", "body": "1", "id": "1"}


def case_hash(case_toml):
    return hashlib.sha256(case_toml.encode()).hexdigest()[:16]


def write_result(path, attrs, history, history_units, snapshots):
    """Write one case's result file atomically. history: name -> 1-D array (rows);
    snapshots: list of (time_s, {field: array})."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temporary_name(path)
    try:
        with h5py.File(tmp, "w") as f:
            for k, v in attrs.items():
                f.attrs[k] = "" if v is None else v
            f.attrs.setdefault("sphcut_version", __version__)
            hg = f.create_group("history")
            for name, values in history.items():
                ds = hg.create_dataset(name, data=np.asarray(values, dtype=np.float64))
                ds.attrs["units"] = history_units[name]
            fg = f.create_group("fields")
            for k, (t, fields) in enumerate(snapshots):
                g = fg.create_group(str(k))
                g.attrs["time_s"] = t
                for name, values in fields.items():
                    ds = g.create_dataset(name, data=values, compression="gzip", shuffle=True)
                    ds.attrs["units"] = FIELD_UNITS[name]
            f.flush()
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def read_result(path):
    """(attrs, history dict, list of snapshots) of a result file."""
    with h5py.File(path, "r") as f:
        attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
        history = {k: f["history"][k][()] for k in f["history"]}
        snaps = []
        for k in sorted(f["fields"], key=int):
            g = f["fields"][k]
            snaps.append((float(g.attrs["time_s"]), {n: g[n][()] for n in g}))
    return attrs, history, snaps
