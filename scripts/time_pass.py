"""One pass of the CPU step against the same pass built from another version of a physics
module, both compiled in one process and timed in turn over the same steps (this machine's
throughput wanders between processes), their results compared bit for bit.

    git show REV:sphcut_cli/physics/integration.py > /tmp/old_integration.py
    NUMBA_NUM_THREADS=1 python scripts/time_pass.py --case cases/ti6al4v.toml --rows 41 \
        --state chip.npz --pass correct --against sphcut_cli.physics.integration=/tmp/old_integration.py

--state is a state saved by scripts/profile_step.py (--advance-mm … --state FILE), so that the
pass is timed deep in the cut; without it the cut is advanced --advance-steps first.
"""
import argparse
import importlib.util
import sys
from pathlib import Path

import numpy as np
from numba import njit, prange

from sphcut_cli.case.load import load_case
from sphcut_cli.engine.cpu import OPTS, CpuEngine
from sphcut_cli.engine.schedule import all_passes, build_loop
from sphcut_cli.physics.build import bodies_build, make_physics
from sphcut_cli.results.checkpoint import STATE_ARRAYS
from sphcut_cli.scenes import build_scene

ROOT = Path(__file__).resolve().parents[1]


def loop_from(module_name, path, p, options):
    """Pass p's loop with the physics built from `path` in place of module `module_name`."""
    spec = importlib.util.spec_from_file_location(module_name, path)
    other = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(other)
    saved = sys.modules[module_name]
    sys.modules[module_name] = other
    try:
        ns = make_physics.__wrapped__(bodies_build(p.bodies, options))
    finally:
        sys.modules[module_name] = saved
    return njit(**OPTS)(build_loop(p, "cpu", ns, {"prange": prange}))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default=str(ROOT / "cases" / "ti6al4v-quick.toml"))
    ap.add_argument("--rows", type=int, default=29)
    ap.add_argument("--set", action="append", default=[], help="a case override, as in sphcut")
    ap.add_argument("--state", type=Path, help="an .npz of profile_step.py's advanced state")
    ap.add_argument("--advance-steps", type=int, default=3000)
    ap.add_argument("--pass", dest="name", default="correct")
    ap.add_argument("--against", required=True, help="MODULE=FILE")
    ap.add_argument("--rounds", type=int, default=10)
    ap.add_argument("--steps", type=int, default=50, help="steps a variant a round")
    a = ap.parse_args()
    case = load_case(a.case, [f"workpiece.particles_over_height={a.rows}"] + a.set)
    scene = build_scene(case, None)
    state, dt = scene.state(), scene.dt
    eng = CpuEngine(scene.options)
    eng.prepare(state)
    first = 0
    if a.state is not None:
        saved = np.load(a.state)
        for k in STATE_ARRAYS:
            setattr(state, k, saved[k].copy())
        first = int(saved["step"])
        eng.prepare(state)
    else:
        for k in range(a.advance_steps):
            eng.step(state, dt, k * dt)
        first = a.advance_steps
    module_name, path = a.against.split("=", 1)
    p = all_passes(scene.options, "cpu")[a.name]
    variants = {"this": eng.loops[a.name], "against": loop_from(module_name, path, p,
                                                                scene.options)}
    for k in range(first, first + 5):   # compiled, the lists built
        eng.step(state, dt, k * dt)
    first += 5

    # the same step from the same state by either variant: the whole state bit for bit
    before = {k: getattr(state, k).copy() for k in STATE_ARRAYS}
    after = {}
    for name, loop in variants.items():
        for k in STATE_ARRAYS:
            setattr(state, k, before[k].copy())
        eng.loops[a.name] = loop
        eng.step(state, dt, first * dt)
        after[name] = {k: getattr(state, k).copy() for k in STATE_ARRAYS}
    same = all(np.array_equal(after["this"][k], after["against"][k]) for k in STATE_ARRAYS)
    print(f"{a.name}: one step from the same state, the two variants' states "
          f"{'the same bit for bit' if same else 'DIFFER'}")
    first += 1

    times = {name: [] for name in variants}
    for _ in range(a.rounds):
        for name, loop in variants.items():
            eng.loops[a.name] = loop
            eng.profile()
            for k in range(first, first + a.steps):
                eng.step(state, dt, k * dt)
            first += a.steps
            times[name].append(eng.pass_time[a.name] / a.steps)
            eng.profile(False)
    for name, v in times.items():
        v = np.array(v) * 1e6
        print(f"  {name:8s} {a.name}: fastest {v.min():8.1f} µs/step, median {np.median(v):8.1f}")
    print(f"  × {np.median(times['against']) / np.median(times['this']):.2f} (medians), "
          f"{min(times['against']) / min(times['this']):.2f} (fastest)")


if __name__ == "__main__":
    main()
