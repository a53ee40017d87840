"""The share of a cutting step's time in each pass of the CPU engine, on the quick cut.

    python scripts/profile_step.py --rows 17 --steps 400

Times each pass of CpuEngine.step (its schedule) separately over --steps steps, after warm-up
steps (and --advance-mm of cut, untimed, so that the chip has formed); NUMBA_NUM_THREADS sets
the threads. Any case: --case cases/validation/rings.toml (then no --rows). --state FILE keeps
the advanced state: written there after advancing, read from there (no advancing) when it exists,
so that a profile deep in the cut can be taken again in seconds (with the case keys it was
written with: the state carries its particles' flags).
"""
import argparse
import time
from pathlib import Path

import numpy as np

from sphcut_cli.case.load import load_case
from sphcut_cli.engine.cpu import CpuEngine
from sphcut_cli.results.checkpoint import STATE_ARRAYS
from sphcut_cli.scenes import build_scene

CASES = Path(__file__).resolve().parents[1] / "cases"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=None, help="workpiece.particles_over_height")
    ap.add_argument("--steps", type=int, default=400)
    ap.add_argument("--case", default=str(CASES / "ti6al4v-quick.toml"))
    ap.add_argument("--set", action="append", default=[], help="a case override, as in sphcut")
    ap.add_argument("--advance-mm", type=float, default=0.0,
                    help="cut this far first (untimed), so the chip has formed")
    ap.add_argument("--state", type=Path, help="an .npz of the advanced state (see above)")
    a = ap.parse_args()
    rows = [] if a.rows is None else [f"workpiece.particles_over_height={a.rows}"]
    case = load_case(a.case, rows + a.set)
    scene = build_scene(case, None)
    state = scene.state()
    eng = CpuEngine(scene.options)
    eng.prepare(state)

    def step(t, dt):
        eng.step(state, dt, t)

    dt = scene.dt
    first = 5
    if a.advance_mm:
        first += int(a.advance_mm * 1e-3 / (case.cut.speed_m_per_min / 60.0) / dt)
    if a.state is not None and a.state.exists():
        saved = np.load(a.state)
        for k in STATE_ARRAYS:
            setattr(state, k, saved[k].copy())
        first = int(saved["step"])
        eng.prepare(state)
        print(f"state after {first} steps read from {a.state}")
    else:
        for k in range(first):
            step(k * dt, dt)
        if a.state is not None:
            np.savez(a.state, step=first, **{k: getattr(state, k) for k in STATE_ARRAYS})
    for k in range(first, first + 5):   # the lists built, the loops compiled
        step(k * dt, dt)
    first += 5
    builds0 = eng.lists.builds
    eng.profile()
    t0 = time.perf_counter()
    for k in range(first, first + a.steps):
        step(k * dt, dt)
    total = time.perf_counter() - t0
    print(f"rows {a.rows}, after {a.advance_mm} mm: {state.n} particles, {a.steps} steps, "
          f"{state.n * a.steps / total:.3g} particle-steps/s (bare passes)")
    times = eng.pass_time
    for name, v in sorted(times.items(), key=lambda kv: -kv[1]):
        print(f"  {name:12s} {100 * v / total:5.1f} %  {1e6 * v / a.steps:8.1f} µs/step")
    print(f"  neighbour-list builds: {eng.lists.builds - builds0} in the {a.steps} steps timed, "
          f"{eng.arrays['nstart'][-1] / state.n:.1f} entries a list")


if __name__ == "__main__":
    main()
