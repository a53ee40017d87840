"""The CPU's pair loop alone, on a cut advanced some steps: the fastest and the median of many
calls in one process (this machine's throughput wanders between processes), and the same loop
over the workpiece's and the tool's particles on their own.

    NUMBA_NUM_THREADS=1 python scripts/time_pair_loop.py --rows 29 --advance-steps 20000

Against another version of the loop, compiled beside this one in the same process (the two
timed in turn, so the machine's wander between processes does not enter), their sums compared
bit for bit:

    git show REV:sphcut_cli/engine/pair_sums.py > /tmp/old_pair_sums.py
    NUMBA_NUM_THREADS=1 python scripts/time_pair_loop.py --rows 29 --advance-steps 3000 \
        --against /tmp/old_pair_sums.py
"""
import argparse
import importlib.util
import inspect
import os
import time
from pathlib import Path

import numpy as np

from sphcut_cli.case.load import load_case
from sphcut_cli.engine.cpu import PAIR_SUM_ARGS, CpuEngine
from sphcut_cli.engine.pair_sums import BLOCKS_FROM_PARTICLES
from sphcut_cli.physics.layout import MAT, MAT_MECHANICAL, PID
from sphcut_cli.scenes import build_scene

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default=str(ROOT / "cases" / "ti6al4v-quick.toml"))
    ap.add_argument("--rows", type=int, default=29)
    ap.add_argument("--set", action="append", default=[], help="a case override, as in sphcut")
    ap.add_argument("--advance-steps", type=int, default=20000)
    ap.add_argument("--calls", type=int, default=40)
    ap.add_argument("--against", type=Path,
                    help="another pair_sums.py, timed beside this one in the same process")
    args = ap.parse_args()
    if args.against:
        # both versions' loops carry the same name and physics build: the disk cache would
        # hand the other one this one's compiled loop
        os.environ["SPHCUT_CACHE_DIR"] = "off"
    scene = build_scene(load_case(Path(args.case),
                                  [f"workpiece.particles_over_height={args.rows}"] + args.set))
    st = scene.state()
    eng = CpuEngine(scene.options)
    eng.prepare(st)
    for k in range(args.advance_steps):
        eng.step(st, scene.dt, k * scene.dt)
    call = eng._args(st, PAIR_SUM_ARGS, scene.dt, 0.0)
    acc = eng.arrays["acc"]

    def timed(items):
        call[0] = np.array(items, dtype=np.int64).reshape(-1, 3)
        ts = call_times(eng.pair_sums["all"], call, acc, args.calls)
        return 1e6 * np.min(ts), 1e6 * np.median(ts)

    items = eng.arrays["items"].copy()
    print(f"{st.n} particles after {args.advance_steps} steps")
    if args.against:
        return against(args, eng, st, scene, items)
    print("pair loop: fastest %.0f µs, median %.0f µs" % timed(items))
    mech = st.mat[st.iv[MAT], MAT_MECHANICAL] > 0.5
    for name, on in (("workpiece (mechanical)", mech), ("tool (thermal-only)", ~mech)):
        if on.any():
            ids = st.iv[PID, on]
            fastest, _ = timed([(0, int(ids.min()), int(ids.max()) + 1)])
            print(f"  {name}: {on.sum()} particles, {fastest:.0f} µs "
                  f"({1e3 * fastest / on.sum():.0f} ns each; one chunk, one layer)")


def call_times(loop, call, acc, calls):
    """Seconds of each of `calls` calls of the pair loop, the sums zeroed before each (they
    would grow from call to call otherwise)."""
    ts = []
    for _ in range(calls):
        acc[:] = 0.0
        t0 = time.perf_counter()
        loop(*call)
        ts.append(time.perf_counter() - t0)
    return ts


def pair_sums_version(path, name):
    """Another version of engine/pair_sums.py (a file), loaded as a module of the engine named
    `name`, beside this one."""
    spec = importlib.util.spec_from_file_location(f"sphcut_cli.engine.{name}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def against(args, eng, st, scene, items):
    """This pair loop and the other file's, timed in turn (four rounds of --calls each), and
    their sums compared."""
    other = pair_sums_version(args.against, "_against")
    loops = {"this": eng.pair_sums["all"],
             "other": other.make_pair_sums(scene.options, st.n >= BLOCKS_FROM_PARTICLES)}
    acc = eng.arrays["acc"]
    sums, best = {}, {k: np.inf for k in loops}
    for _ in range(4):
        for name, loop in loops.items():
            names = list(inspect.signature(loop.py_func).parameters)
            call = eng._args(st, names, scene.dt, 0.0)
            call[0] = items
            best[name] = min(best[name], min(call_times(loop, call, acc, args.calls)))
            sums[name] = acc.copy()
    print(f"pair loop, fastest of {4 * args.calls}: this {1e6 * best['this']:.0f} µs, "
          f"{args.against} {1e6 * best['other']:.0f} µs "
          f"({best['other'] / best['this']:.2f}× this)")
    same = np.array_equal(sums["this"], sums["other"], equal_nan=True)
    print("the sums the same bit for bit" if same else
          f"the sums differ: largest difference {np.nanmax(abs(sums['this'] - sums['other'])):.3g}")


if __name__ == "__main__":
    main()
