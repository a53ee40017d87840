"""Steady-state cutting forces from a force history (method.md §4)."""
import numpy as np

SETTLE_FRACTION = 0.3   # the paper's forces settle after about 30 % of the cut
CONTACT_FRACTION = 0.8  # contact is established once Fc reaches this share of its late mean
BLOCKS = 5              # the steady window's blocks for the standard error of its mean


def steady_start(time, Fc, settle_fraction=SETTLE_FRACTION, planned_end_s=None):
    """Detected start of the steady window [s]: the later of settle_fraction of the cut's time
    (planned_end_s, the whole cut's, for a cut that stopped early; else the history's) and the
    first time Fc reaches CONTACT_FRACTION of its mean over the history's last half."""
    time, Fc = np.asarray(time, float), np.asarray(Fc, float)
    late = Fc[time > 0.5 * time[-1]]
    reached = np.nonzero(Fc >= CONTACT_FRACTION * late.mean())[0] if late.size else []
    t_contact = time[reached[0]] if len(reached) else time[-1]
    end = time[-1] if planned_end_s is None else max(planned_end_s, time[-1])
    return float(max(settle_fraction * end, t_contact))


def steady_window(time, start_s):
    """Rows of the history whose interval ends after start_s (at least the last row)."""
    time = np.asarray(time, dtype=float)
    keep = time > start_s
    if not keep.any():
        keep[-1] = True
    return keep


def steady_forces(history, start_s=None, planned_end_s=None):
    """Time-weighted means of Fc and Ft (N/mm) over the steady window (from start_s, or detected),
    their standard deviations across rows (the signal's scatter), and the standard error of each
    mean by batch means (Fc_sem, Ft_sem: the window cut into BLOCKS equal parts, the spread of
    their means over √BLOCKS; neighbouring rows are correlated, so the scatter over √rows would
    understate it). Rows are interval averages, so each is weighted by its interval.
    planned_end_s: the whole cut's time, where the history stopped early (steady_start)."""
    t = np.asarray(history["time"], dtype=float)
    detected = start_s is None
    if detected:
        start_s = steady_start(t, history["Fc"], planned_end_s=planned_end_s)
    dt = np.diff(np.concatenate([[0.0], t]))
    keep = steady_window(t, start_s)
    w = dt[keep] / dt[keep].sum()
    out = {"window_start_s": float(t[keep][0] - dt[keep][0]), "window_end_s": float(t[-1]),
           "window": "detected" if detected else "named in the case"}
    for name in ("Fc", "Ft"):
        v = np.asarray(history[name], dtype=float)[keep]
        mean = float((w * v).sum())
        out[name] = mean
        out[f"{name}_std"] = float(np.sqrt((w * (v - mean) ** 2).sum()))
        out[f"{name}_sem"] = batch_means_error(v, dt[keep])
    return out


def batch_means_error(values, weights, blocks=BLOCKS):
    """Standard error of the weighted mean of values by batch means [their unit]; 0 where the
    window has fewer rows than blocks."""
    if len(values) < blocks:
        return 0.0
    parts = np.array_split(np.arange(len(values)), blocks)
    means = np.array([np.average(values[k], weights=weights[k]) for k in parts])
    return float(means.std(ddof=1) / np.sqrt(blocks))


def steady_enough(history, speed_m_per_s, window_mm, tolerance, start_s=None,
                  planned_end_s=None):
    """method.md §4: the early-stop test of a cut's force history so far. True when its steady
    window (from start_s, or detected as steady_forces does for a cut planned to end at
    planned_end_s, so that it starts where the whole cut's would) spans at least window_mm of
    cut and, for Fc and Ft both, (a) the means of the window's first and second halves differ
    by less than tolerance × the window's mean (no drift) and (b) the window mean's
    batch-means standard error is below tolerance × the mean (the mean is known)."""
    t = np.asarray(history["time"], dtype=float)
    if t.size < 4 * BLOCKS:
        return False
    start = (steady_start(t, history["Fc"], planned_end_s=planned_end_s) if start_s is None
             else start_s)
    if (t[-1] - start) * speed_m_per_s * 1e3 < window_mm:
        return False
    dt = np.diff(np.concatenate([[0.0], t]))
    rows = np.nonzero(steady_window(t, start))[0]
    if rows.size < 2 * BLOCKS:
        return False
    first, second = rows[:rows.size // 2], rows[rows.size // 2:]
    for name in ("Fc", "Ft"):
        v = np.asarray(history[name], dtype=float)
        mean = abs(np.average(v[rows], weights=dt[rows]))
        drift = abs(np.average(v[first], weights=dt[first])
                    - np.average(v[second], weights=dt[second]))
        if drift >= tolerance * mean or batch_means_error(v[rows], dt[rows]) >= tolerance * mean:
            return False
    return True
