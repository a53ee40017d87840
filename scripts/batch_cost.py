"""The bare step's throughput against the number of grid points batched in one state, the counts
alternated round by round so that the machine's wander hits each alike; rounds in which the
host stole more than 3 % of the CPU time are shown and left out of the summary.

    NUMBA_NUM_THREADS=2 python scripts/batch_cost.py cases/ti6al4v.toml --rows 41 --points 1 2
"""
import argparse
import time
from pathlib import Path

from sphcut_cli.bench.speed import step_throughput
from sphcut_cli.case.load import load_case


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case_file", type=Path)
    ap.add_argument("--rows", type=int, required=True)
    ap.add_argument("--points", type=int, nargs="+", required=True)
    ap.add_argument("--rounds", type=int, default=3, help="clean rounds wanted of each count")
    ap.add_argument("--max-minutes", type=float, default=7.0)
    ap.add_argument("--seconds", type=float, default=6.0, help="timed stepping per measurement")
    a = ap.parse_args()
    case = load_case(a.case_file, [f"workpiece.particles_over_height={a.rows}"])
    grid = [(mu0, q) for mu0 in (0.6, 0.81, 1.0) for q in (2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.03,
                                                             5.5, 6.0)]
    clean = {n: [] for n in a.points}
    t0 = time.time()
    while (time.time() - t0 < 60 * a.max_minutes
           and min(len(v) for v in clean.values()) < a.rounds):
        for n in a.points:
            r = step_throughput(case, "cpu", points=grid[:n], min_seconds=a.seconds)
            stolen = r["cpu_stolen_share"] or 0.0
            print(f"{n} points, {r['n_particles']} particles: "
                  f"{r['particle_steps_per_s']:.3g} particle-steps/s, {100 * stolen:.1f} % stolen",
                  flush=True)
            if stolen < 0.03:
                clean[n].append(r["particle_steps_per_s"])
    for n, values in clean.items():
        print(f"{n} points: " + ", ".join(f"{v:.3g}" for v in values))


if __name__ == "__main__":
    main()
