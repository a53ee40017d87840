"""Run a bench suite: speed against size, accuracy against cost, the stability map, the peer;
return one JSON-able body. Every number comes from a run made here, now."""
import math
import os
import platform
import tempfile
import time
from pathlib import Path

from ..case.load import load_case
from ..results.h5 import read_result
from .convergence import force_convergence
from .metrics import force_error, heat_step_error, pareto_front, plate_period_error
from .speed import stolen_note, step_throughput
from .suites import PAPER, SUITES

CASES = Path(__file__).resolve().parents[2] / "cases"


def machine():
    import numba
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next((ln.split(":", 1)[1].strip() for ln in f if ln.startswith("model name")),
                       cpu)
    except OSError:
        pass
    return dict(host=platform.node(), cpu=cpu, cores=os.cpu_count(),
                numba_threads=numba.config.NUMBA_NUM_THREADS, python=platform.python_version(),
                numba=numba.__version__)


def speed_vs_size(suite, engines, say):
    rows = []
    for engine in engines:
        for n in suite.speed_rows:
            # the solid scheme's bare step, comparable with earlier numbers and the peer: the
            # workpiece alone (a conducting tool adds cheaper, thermal-only particles; the
            # accuracy runs time the cut as the cases run it)
            case = load_case(CASES / PAPER, [f"workpiece.particles_over_height={n}",
                                             "tool.thermal=false"])
            r = step_throughput(case, engine, min_seconds=suite.speed_seconds)
            per_mm = r["n_steps_per_case"] / case.cut.length_mm
            r.update(rows=n, steps_per_mm=per_mm, wall_s_per_mm=per_mm / r["steps_per_s"])
            rows.append(r)
            say(f"speed {engine} rows={n}: {r['n_particles']} particles, "
                f"{r['particle_steps_per_s']:.3g} particle-steps/s, "
                f"{r['wall_s_per_mm']:.3g} s per mm of cut" + stolen_note(r))
    by = {(r["engine"], r["rows"]): r for r in rows}
    for r in rows:
        cpu = by.get(("cpu", r["rows"]))
        r["speedup_over_cpu"] = (r["particle_steps_per_s"] / cpu["particle_steps_per_s"]
                                 if cpu else None)
    return rows


def _simulate(run, engine, out_dir):
    from ..simulate import run_case
    over = list(run.overrides) + [f'numerics.engine="{engine}"']
    case = load_case(CASES / run.case_file, over)
    t0 = time.perf_counter()
    (res,) = run_case(case, out_dir, plots=False)
    wall = time.perf_counter() - t0
    _, history, snaps = read_result(res.path)
    return case, res, history, snaps, wall


def _row(run, res, wall):
    """One run's record. loop_s, the cost on the charts, is the time loop without the first
    step, where numba compiles (a new option set compiles its kernels once per process)."""
    pps = res.particle_steps_per_s
    loop = res.n_particles * res.n_steps / pps if pps > 0 else wall
    return dict(group=run.group, label=run.label, setting=run.setting, status=res.status,
                reason=res.failure_reason, wall_s=wall, loop_s=loop,
                n_particles=res.n_particles, n_steps=res.n_steps, particle_steps_per_s=pps)


def accuracy_vs_cost(suite, engine, say):
    rows, reference = [], None
    with tempfile.TemporaryDirectory() as tmp:
        for k, run in enumerate(suite.accuracy):
            case, res, h, snaps, wall = _simulate(run, engine, Path(tmp) / str(k))
            row = _row(run, res, wall)
            if res.status != "complete":
                row["error"] = math.nan
            elif run.group == "plate":
                row["error"] = plate_period_error(case, h)
                row["error_of"] = "period vs thin-plate theory"
            elif run.group == "heat":
                row["error"] = heat_step_error(case, snaps[-1])
                row["error_of"] = "L2 of T vs erf profile"
            else:
                wp = case.workpiece
                row.update(Fc=res.forces["Fc"], Ft=res.forces["Ft"],
                           dx_m=wp.height_mm * 1e-3 / (wp.particles_over_height - 1),
                           Fc_scatter=res.forces.get("Fc_std", math.nan),
                           Ft_scatter=res.forces.get("Ft_std", math.nan))
                if reference is None:
                    reference = row
                    row["error"] = 0.0
                    row["error_of"] = "reference"
                else:
                    row["error"], row["err_Fc"], row["err_Ft"] = force_error(row, reference)
                    row["error_of"] = f"forces vs {reference['label']}"
            rows.append(row)
            say(f"accuracy {run.label}: {res.status}, error {row['error']:.3g}, "
                f"{row['loop_s']:.1f} s")
    for group in sorted({r["group"] for r in rows}):
        members = [i for i, r in enumerate(rows) if r["group"] == group
                   and math.isfinite(r["error"]) and r.get("error_of") != "reference"]
        for j in pareto_front([(rows[i]["loop_s"], rows[i]["error"]) for i in members]):
            rows[members[j]]["pareto"] = True
    return rows


def stability_map(suite, engine, say):
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for k, run in enumerate(suite.stability):
            case, res, h, snaps, wall = _simulate(run, engine, Path(tmp) / str(k))
            row = _row(run, res, wall)
            if res.status == "complete" and run.group == "cut":
                row.update(Fc=res.forces["Fc"], Ft=res.forces["Ft"])
            elif res.status == "complete" and run.group == "plate":
                row["period_error"] = plate_period_error(case, h)
            rows.append(row)
            say(f"stability {run.label}: {res.status}"
                f"{' — ' + res.failure_reason[:90] if res.failure_reason else ''}")
    return rows


def run_suite(name, engine="cpu", say=print, peer=True):
    suite = SUITES[name]
    engines = ["cpu"] if engine == "cpu" else ["cpu", engine]
    t0 = time.perf_counter()
    body = dict(suite=name, engine=engine, machine=machine(),
                started=time.strftime("%Y-%m-%dT%H:%M:%S%z"))
    body["speed"] = speed_vs_size(suite, engines, say)
    body["accuracy"] = accuracy_vs_cost(suite, engine, say)
    body["convergence"] = force_convergence(body["accuracy"], load_case(CASES / PAPER))
    body["stability"] = stability_map(suite, engine, say)
    if peer:
        from .peer import compare_rings
        body["peer"] = compare_rings(name, say)
    body["total_s"] = time.perf_counter() - t0
    return body
