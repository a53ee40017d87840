"""Two checkouts of sphcut side by side, in one run on one machine: the bare step's throughput
on the quick cut and the rings, and full quick cuts with their steady forces.

    python scripts/compare_engines.py --base /path/to/other/checkout --rows 17 29 --out cmp.json

Each measurement runs in a fresh process whose PYTHONPATH is the checkout measured (and its own
numba cache), one after the other, so both share the machine and nothing else runs.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]


def worker(kind, rows, seconds):
    from sphcut_cli.bench.speed import step_throughput
    from sphcut_cli.case.load import load_case
    root = Path(os.environ["SPHCUT_TREE"])
    if kind == "rings":
        case = load_case(root / "cases" / "validation" / "rings.toml", [])
        out = step_throughput(case, "cpu", min_seconds=seconds)
    else:
        case = load_case(root / "cases" / "ti6al4v-quick.toml",
                         [f"workpiece.particles_over_height={rows}"])
        if kind == "step":
            out = step_throughput(case, "cpu", min_seconds=seconds)
            out["s_per_mm"] = out["n_steps_per_case"] / case.cut.length_mm / out["steps_per_s"]
        else:
            import time

            from sphcut_cli.simulate import run_case
            t0 = time.perf_counter()
            keep = os.environ.get("SPHCUT_KEEP")   # a directory to keep the result files in
            with tempfile.TemporaryDirectory() as tmp:
                (res,) = run_case(case, Path(keep) / f"rows{rows}" if keep else tmp,
                                  plots=False)
            wall = time.perf_counter() - t0
            f = res.forces
            out = dict(status=res.status, n_particles=res.n_particles, n_steps=res.n_steps,
                       wall_s=wall, s_per_mm=wall / case.cut.length_mm,
                       particle_steps_per_s=res.particle_steps_per_s,
                       Fc=f["Fc"], Ft=f["Ft"], Fc_sem=f.get("Fc_sem"), Ft_sem=f.get("Ft_sem"))
    print("RESULT " + json.dumps(out))


def measure(tree, kind, rows, threads, seconds):
    env = dict(os.environ, PYTHONPATH=str(tree), SPHCUT_TREE=str(tree),
               NUMBA_NUM_THREADS=str(threads),
               NUMBA_CACHE_DIR=str(Path(tree) / ".numba_cache"))
    if str(HERE) not in sys.path:   # this checkout's bench helpers, whatever the worker's
        sys.path.insert(0, str(HERE))
    from sphcut_cli.bench.speed import cpu_ticks, stolen_share
    ticks = cpu_ticks()
    r = subprocess.run([sys.executable, __file__, "--worker", kind, "--rows", str(rows),
                        "--seconds", str(seconds)], env=env, capture_output=True, text=True)
    line = [ln for ln in r.stdout.splitlines() if ln.startswith("RESULT ")]
    if r.returncode != 0 or not line:
        raise SystemExit(f"{tree} {kind} {rows}: {r.stderr[-2000:]}")
    # the host's load over the whole process (a virtual machine's throughput follows it)
    return dict(json.loads(line[-1][7:]), process_cpu_stolen_share=stolen_share(ticks, cpu_ticks()))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--base", help="the other checkout")
    ap.add_argument("--rows", type=int, nargs="+", default=[17, 29])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--no-full", action="store_true", help="throughput only, no full cuts")
    ap.add_argument("--base-from", help="take the base's rows from this earlier --out JSON "
                    "(the same machine), measuring this checkout only")
    ap.add_argument("--out")
    ap.add_argument("--worker")
    a = ap.parse_args()
    if a.worker:
        return worker(a.worker, a.rows[0], a.seconds)
    trees = {"base": Path(a.base).resolve(), "this": HERE}
    earlier = {}
    if a.base_from:
        earlier = {(r["kind"], r["rows"]): r["base"]
                   for r in json.loads(Path(a.base_from).read_text())}
    table = []
    jobs = [("rings", 0)] + [("step", r) for r in a.rows]
    if not a.no_full:
        jobs += [("cut", r) for r in a.rows]
    for kind, rows in jobs:
        row = dict(kind=kind, rows=rows)
        for label, tree in trees.items():
            if label == "base" and (kind, rows) in earlier:
                row[label] = earlier[(kind, rows)]
                continue
            row[label] = measure(tree, kind, rows, a.threads, a.seconds)
            print(label, kind, rows, json.dumps(row[label]), flush=True)
        pb = row["base"].get("particle_steps_per_s") or 0
        row["speedup"] = row["this"]["particle_steps_per_s"] / pb if pb else None
        table.append(row)
    if a.out:
        Path(a.out).write_text(json.dumps(table, indent=1))


if __name__ == "__main__":
    main()
