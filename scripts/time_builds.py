"""The first step's compilation of a cut for several builds, one after the other in one process,
the disk cache off: what a build compiles that an earlier one has not.

    NUMBA_NUM_THREADS=1 python scripts/time_builds.py [--rows 13] \\
        [--set 'numerics.return_norm="reference_solver"'] [--set numerics.energy_books=false]

The quick case as it is first, then the case with each --set in turn.
"""
import argparse
import os
import time

os.environ["SPHCUT_CACHE_DIR"] = "off"

from sphcut_cli.case.load import load_case  # noqa: E402
from sphcut_cli.engine.cpu import CpuEngine  # noqa: E402
from sphcut_cli.scenes import build_scene  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--case", default="cases/ti6al4v-quick.toml")
    ap.add_argument("--rows", type=int, default=13)
    ap.add_argument("--set", action="append", default=[])
    args = ap.parse_args()
    for over in [None] + args.set:
        case = load_case(args.case, [f"workpiece.particles_over_height={args.rows}"]
                         + ([over] if over else []))
        scene = build_scene(case)
        state = scene.state()
        engine = CpuEngine(scene.options)
        t0 = time.perf_counter()
        engine.prepare(state)
        engine.step(state, scene.dt)
        print(f"{over or 'the case as it is'}: first step {time.perf_counter() - t0:.1f} s",
              flush=True)


if __name__ == "__main__":
    main()
