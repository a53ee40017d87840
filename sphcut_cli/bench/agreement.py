"""Two engines on one state: advance copies for a few steps, compare column by column."""
import copy

import numpy as np

from ..simulate import make_engine

FIELDS = ("s", "d", "aux", "cont", "iv")


def advance_copies(state, options, dt, n_steps, engines):
    """{engine name: host state after n_steps of dt from a copy of state}."""
    out = {}
    for name in engines:
        st = copy.deepcopy(state)
        engine = make_engine(name, options)
        engine.prepare(st)
        for k in range(n_steps):
            engine.step(st, dt, k * dt)
        out[name] = engine.host(st)
    return out


def relative_differences(a, b, fields=FIELDS):
    """{field: max over columns of max |a − b| / max |a|}, particles matched by id."""
    ia, ib = a.by_id(), b.by_id()
    report = {}
    for k in fields:
        x, y = getattr(a, k)[:, ia], getattr(b, k)[:, ib]
        scale = np.maximum(np.abs(x).max(axis=1, keepdims=True), 1e-300)
        report[k] = float((np.abs(x - y) / scale).max())
    return report
