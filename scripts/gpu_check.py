"""The GPU check, one call on a GPU machine, well under 8 minutes:

1. agreement: the quick cut (0.1 mm) on the CPU and the CUDA engine, fp64: force histories and
   final fields, and the state after 10 steps (round-off only);
2. throughput: particle-steps per second of the bare step for single cases of ~6 k, 11 k, 50 k and
   150 k particles and for the batched 25 × 11 k sweep, fp64 and fp32, with the CPU engine of the
   same machine on the 11 k case for the speedup;

prints the table and writes gpu_check.json. Run:  python3 scripts/gpu_check.py --out DIR
(`--smoke` runs the same code on tiny sizes, on any engine, for the test suite).
"""
import argparse
import json
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sphcut_cli.bench.agreement import advance_copies, relative_differences  # noqa: E402
from sphcut_cli.bench.speed import step_throughput  # noqa: E402
from sphcut_cli.bench.suites import SYMPLECTIC_CUT  # noqa: E402
from sphcut_cli.case.load import load_case  # noqa: E402
from sphcut_cli.results.h5 import read_result  # noqa: E402
from sphcut_cli.scenes import build_scene  # noqa: E402
from sphcut_cli.simulate import run_case  # noqa: E402

PAPER, QUICK = ROOT / "cases" / "ti6al4v.toml", ROOT / "cases" / "ti6al4v-quick.toml"
# particles_over_height of the paper case → about 6 k, 11 k, 50 k and 150 k particles
SIZES = {"6k": 30, "11k": 41, "50k": 88, "150k": 152}
SMOKE_SIZES = {"tiny": 25, "small": 29}
# agreement tolerances, stated before the run: forces are interval averages over ~7000 steps of
# plastic flow, where round-off (FMA contraction on the GPU) grows; fields after 10 steps are
# compared at round-off
FORCE_TOL = 0.02      # |ΔF| averaged over the history / mean |F|
POSITION_TOL = 1e-3   # max |Δx| / dx at the end of the 0.1 mm cut
TEN_STEP_TOL = 1e-9   # max relative difference of any state column after 10 steps


def environment():
    import numba
    from numba import cuda
    env = dict(python=platform.python_version(), numba=numba.__version__,
               cuda_implementation=getattr(cuda, "implementation", "?"),
               cpu_threads=numba.config.NUMBA_NUM_THREADS, host=platform.node())
    try:
        import numba_cuda
        env["numba_cuda"] = numba_cuda.__version__
    except Exception:
        pass
    if cuda.is_available():
        dev = cuda.get_current_device()
        env.update(gpu=dev.name.decode() if isinstance(dev.name, bytes) else str(dev.name),
                   compute_capability=list(dev.compute_capability),
                   driver=list(cuda.cudadrv.driver.driver.get_version()))
    return env


def ten_step_difference(case, engine_b):
    scene = build_scene(case, [(0.5, 2.0), (1.2, 4.0)])
    states = advance_copies(scene.state(), scene.options, scene.dt, 10, ("cpu", engine_b))
    return relative_differences(states["cpu"], states[engine_b], fields=("s",))["s"]


def agreement(engine_b, smoke):
    over = ["cut.length_mm=0.1"] + (["workpiece.particles_over_height=13", "cut.length_mm=0.02",
                                     "workpiece.length_mm=0.8"] if smoke else [])
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        runs = {}
        for name in ("cpu", engine_b):
            case = load_case(QUICK, over + [f'numerics.engine="{name}"'])
            t0 = time.perf_counter()
            (res,) = run_case(case, Path(tmp) / name, plots=False)
            _, hist, snaps = read_result(res.path)
            runs[name] = (hist, snaps[-1][1], time.perf_counter() - t0, res)
        (ha, fa, wa, ra), (hb, fb, wb, rb) = runs["cpu"], runs[engine_b]
        dx = build_scene(load_case(QUICK, over)).dx
        for f in ("Fc", "Ft"):
            out[f"{f}_mean_abs_diff_rel"] = float(np.abs(ha[f] - hb[f]).mean()
                                                  / max(np.abs(ha[f]).mean(), 1e-30))
            out[f"{f}_mean_cpu"], out[f"{f}_mean_{engine_b}"] = float(ha[f].mean()), float(hb[f].mean())
        out["max_position_diff_over_dx"] = float(max(np.abs(fa["x"] - fb["x"]).max(),
                                                     np.abs(fa["y"] - fb["y"]).max()) / dx)
        out["max_T_diff_K"] = float(np.abs(fa["T"] - fb["T"]).max())
        out["wall_s"] = {"cpu": wa, engine_b: wb}
        out["status"] = {"cpu": ra.status, engine_b: rb.status}
        out["ten_step_max_rel_diff"] = ten_step_difference(load_case(QUICK, over), engine_b)
    out["pass"] = bool(out["Fc_mean_abs_diff_rel"] <= FORCE_TOL
                       and out["Ft_mean_abs_diff_rel"] <= FORCE_TOL
                       and out["max_position_diff_over_dx"] <= POSITION_TOL
                       and out["ten_step_max_rel_diff"] <= TEN_STEP_TOL)
    out["tolerances"] = dict(force=FORCE_TOL, position_over_dx=POSITION_TOL,
                             ten_step=TEN_STEP_TOL)
    return out


def throughput(engine, smoke, seconds):
    sizes = SMOKE_SIZES if smoke else SIZES
    rows = []
    for precision in ("float64", "float32"):
        for label, n_rows in sizes.items():
            case = load_case(PAPER, [f"workpiece.particles_over_height={n_rows}",
                                     f'numerics.precision="{precision}"'])
            rows.append(dict(label=label, **step_throughput(case, engine, min_seconds=seconds)))
            print(_row(rows[-1]), flush=True)
        label = "25x" + ("small" if smoke else "11k")
        case = load_case(PAPER, [f"workpiece.particles_over_height="
                                 f"{sizes['small' if smoke else '11k']}",
                                 f'numerics.precision="{precision}"'])
        grid = [(m, q) for m in case.sweep.mu0 for q in case.sweep.q]
        rows.append(dict(label=label, **step_throughput(case, engine, points=grid,
                                                        min_seconds=seconds)))
        print(_row(rows[-1]), flush=True)
    # the sweep's batch with the symplectic Euler scheme at its cut step (2.03× the
    # predictor–corrector's): the full-cut column is what a sweep point takes
    n_sweep = sizes['small' if smoke else '11k']
    case = load_case(PAPER, [f"workpiece.particles_over_height={n_sweep}", *SYMPLECTIC_CUT])
    grid = [(m, q) for m in case.sweep.mu0 for q in case.sweep.q]
    rows.append(dict(label=("25x" + ("small" if smoke else "11k")) + "-se",
                     **step_throughput(case, engine, points=grid, min_seconds=seconds)))
    print(_row(rows[-1]), flush=True)
    case = load_case(PAPER, [f"workpiece.particles_over_height={sizes['small' if smoke else '11k']}"])
    rows.append(dict(label="cpu-reference", **step_throughput(case, "cpu", min_seconds=seconds)))
    print(_row(rows[-1]), flush=True)
    return rows


def _row(r):
    full = r["n_steps_per_case"] / r["steps_per_s"]
    return (f"{r['label']:>14} {r['engine']:>5} {r['precision']:>8} {r['n_particles']:>9} "
            f"{r['n_cases']:>3} {r['particle_steps_per_s']:>11.3e} {r['steps_per_s']:>9.1f} "
            f"{full:>9.1f} {r['setup_and_compile_s']:>7.1f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("gpu-check"))
    ap.add_argument("--engine", default="cuda")
    ap.add_argument("--smoke", action="store_true")
    ap.add_argument("--seconds", type=float, default=2.0, help="least timed seconds per size")
    args = ap.parse_args()
    t0 = time.perf_counter()
    report = dict(environment=environment(), engine=args.engine, smoke=args.smoke)
    print(json.dumps(report["environment"]), flush=True)
    report["agreement"] = agreement(args.engine, args.smoke)
    print("agreement:", json.dumps(report["agreement"]), flush=True)
    print(f"{'case':>14} {'eng':>5} {'prec':>8} {'particles':>9} {'B':>3} {'p-steps/s':>11} "
          f"{'steps/s':>9} {'full-cut s':>9} {'setup s':>7}")
    report["throughput"] = throughput(args.engine, args.smoke, args.seconds)
    report["total_s"] = time.perf_counter() - t0
    args.out.mkdir(parents=True, exist_ok=True)
    tmp = args.out / f".gpu_check.json.{os.getpid()}"
    tmp.write_text(json.dumps(report, indent=1))
    tmp.replace(args.out / "gpu_check.json")
    print(f"wrote {args.out / 'gpu_check.json'} in {report['total_s']:.0f} s")
    return 0 if report["agreement"]["pass"] else 1


if __name__ == "__main__":
    sys.exit(main())
