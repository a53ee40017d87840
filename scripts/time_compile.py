"""How long the CPU's pair loop takes to compile, for this version and others, in one process
(a machine's speed wanders between processes), in turn:

    git show REV:sphcut_cli/engine/pair_sums.py > /tmp/old_pair_sums.py
    NUMBA_NUM_THREADS=1 python scripts/time_compile.py \
        /tmp/old_pair_sums.py sphcut_cli/engine/pair_sums.py /tmp/old_pair_sums.py ...

Each file is loaded as a module of the engine and its pair loop (the blocks, or with --one-at-a-time
the one-pair walk) built for the quick cut at --rows and called once: compilation and one call.
"""
import argparse
import os
import time
from pathlib import Path

from sphcut_cli.case.load import load_case
from sphcut_cli.engine.cpu import PAIR_SUM_ARGS, CpuEngine
from sphcut_cli.scenes import build_scene
from time_pair_loop import pair_sums_version   # scripts/, beside this file

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("modules", nargs="+", type=Path, help="versions of engine/pair_sums.py")
    ap.add_argument("--rows", type=int, default=29)
    ap.add_argument("--one-at-a-time", action="store_true")
    a = ap.parse_args()
    # a loop found in the cache would be loaded, not compiled
    os.environ["SPHCUT_CACHE_DIR"] = "off"
    case = load_case(ROOT / "cases" / "ti6al4v-quick.toml",
                     [f"workpiece.particles_over_height={a.rows}"])
    scene = build_scene(case)
    state = scene.state()
    eng = CpuEngine(scene.options, blocks=False)
    eng.prepare(state)
    eng.step(state, scene.dt, 0.0)   # the lists built, the other loops compiled
    args = eng._args(state, PAIR_SUM_ARGS, scene.dt, 0.0)
    for k, path in enumerate(a.modules):
        pair_sums = pair_sums_version(path, f"_timed{k}").make_pair_sums(scene.options,
                                                                        not a.one_at_a_time)
        t0 = time.perf_counter()
        pair_sums(*args)
        print(f"{path}: {time.perf_counter() - t0:.1f} s to compile and call once", flush=True)


if __name__ == "__main__":
    main()
