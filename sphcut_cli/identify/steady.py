"""Steady-state cutting forces from a force history (method.md §4)."""
import numpy as np

SETTLE_FRACTION = 0.3   # the paper's forces settle after about 30 % of the cut


def steady_window(time, settle_fraction=SETTLE_FRACTION):
    """Rows of the history after settle_fraction of the simulated time (at least one row)."""
    time = np.asarray(time, dtype=float)
    keep = time > settle_fraction * time[-1]
    if not keep.any():
        keep[-1] = True
    return keep


def steady_forces(history, settle_fraction=SETTLE_FRACTION):
    """Time-weighted means of Fc and Ft (N/mm) over the steady window and their standard
    deviations across rows; rows are interval averages, so each is weighted by its interval."""
    t = np.asarray(history["time"], dtype=float)
    dt = np.diff(np.concatenate([[0.0], t]))
    keep = steady_window(t, settle_fraction)
    w = dt[keep] / dt[keep].sum()
    out = {"window_start_s": float(t[keep][0] - dt[keep][0]), "window_end_s": float(t[-1])}
    for name in ("Fc", "Ft"):
        v = np.asarray(history[name], dtype=float)[keep]
        mean = float((w * v).sum())
        out[name] = mean
        out[f"{name}_std"] = float(np.sqrt((w * (v - mean) ** 2).sum()))
    return out
