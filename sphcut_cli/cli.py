"""The sphcut command line (typer): parse → call → print. No numerics here.

Exit status: 0 success · 1 a simulation failed · 2 bad input (one line naming file and key).
"""
import json
import sys
import time
from contextlib import contextmanager
from pathlib import Path
from typing import List, Optional

import typer
from rich.console import Console

from . import __version__
from .case.load import CaseError, case_to_toml, load_case

app = typer.Typer(add_completion=False, no_args_is_help=True, rich_markup_mode=None,
                  help="SPH simulation of orthogonal cutting (Ti6Al4V) and identification of the "
                       "friction law μ(T) = μ0 [1 − θ^q] from measured cutting forces.")
err = Console(stderr=True)

CHECKPOINT_HELP = ("Save a checkpoint every this many seconds of wall time, and resume from "
                   "the one a killed run left (0: no checkpoints).")
SET_HELP = ("Override a case key, e.g. --set cut.speed_m_per_min=200 or "
            "--set numerics.engine=\"cpu\"; repeatable, typed and checked like the file.")


def _fail(message, code):
    err.print(f"sphcut: {message}", markup=False, highlight=False, soft_wrap=True)
    raise typer.Exit(code)


def _bad_input():
    from .errors import Refused, Unavailable
    from .identify.fit import FitError
    from .sweep import SweepError
    return CaseError, SweepError, FitError, Unavailable, Refused


def _failed_to_run():
    from .errors import DeviceFailure
    from .slurm import SlurmError
    return DeviceFailure, SlurmError


@contextmanager
def _exit_codes(source=None):
    """The one map from sphcut's errors to exit statuses, each reported in one line: bad input
    (a case, a sweep directory, a fit, what cannot run here) 2; a device or Slurm failure 1.
    source (the case file) prefixes the errors that do not name their own file."""
    from .errors import DeviceFailure, Refused, Unavailable
    try:
        yield
    except _bad_input() as e:
        _fail(f"{source}: {e}" if source and isinstance(e, (Unavailable, Refused)) else str(e), 2)
    except _failed_to_run() as e:
        _fail(f"{source}: {e}" if source and isinstance(e, DeviceFailure) else str(e), 1)


def _load(case_file, overrides):
    import warnings

    from .errors import CaseWarning
    with _exit_codes(), warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CaseWarning)
        case = load_case(case_file, overrides)
    for w in caught:
        if issubclass(w.category, CaseWarning):
            _say(f"sphcut: {case_file}: warning: {w.message}")
    return case


def _version(value: bool):
    if value:
        print(f"sphcut {__version__}")
        raise typer.Exit(0)


@app.callback()
def main(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                      help="Print the version and exit.")):
    pass


@app.command()
def run(case_file: Path = typer.Argument(..., help="Case file (.toml or .yaml)."),
        out: Path = typer.Option(Path("results"), "--out", help="Directory for result files."),
        set_: Optional[List[str]] = typer.Option(None, "--set", help=SET_HELP),
        print_case: bool = typer.Option(False, "--print-case",
                                        help="Print the resolved case as TOML and exit."),
        checkpoint_every: float = typer.Option(300.0, "--checkpoint-every", min=0,
                                               help=CHECKPOINT_HELP),
        as_json: bool = typer.Option(False, "--json", help="Print one JSON object on stdout.")):
    """Simulate one case (a cut, or a validation scene) and write its HDF5 result file.

    For a cutting case the result holds the cutting force Fc and thrust force Ft (N/mm) as
    interval averages over time, energies, and field snapshots (plastic strain, temperature…).
    """
    case = _load(case_file, set_)
    if print_case:
        sys.stdout.write(case_to_toml(case))
        raise typer.Exit(0)
    from .simulate import run_case
    with _exit_codes(case_file), _progress(as_json) as progress:
        results = run_case(case, out, progress=progress,
                           checkpoint_every_s=checkpoint_every or None)
    failed = [r for r in results if r.status != "complete"]
    if as_json:
        body = results[0].summary() if len(results) == 1 else [r.summary() for r in results]
        print(json.dumps(body))
    _print_results(results)
    raise typer.Exit(1 if failed else 0)


def _print_results(results):
    for r in results:
        line = f"{r.name}: {r.status}, {r.n_particles} particles, {r.n_steps} steps, " \
               f"{r.wall_time_s:.1f} s, {r.particle_steps_per_s:.3g} particle-steps/s → {r.path}"
        err.print(line, markup=False, highlight=False, soft_wrap=True)
        if r.forces:
            f = r.forces
            err.print(f"  steady forces (t > {f['window_start_s'] * 1e6:.3g} µs): "
                      f"Fc = {f['Fc']:.1f} ± {f['Fc_sem']:.1f} N/mm, "
                      f"Ft = {f['Ft']:.1f} ± {f['Ft_sem']:.1f} N/mm (± the mean's standard "
                      f"error; the signal scatters by {f['Fc_std']:.1f}, {f['Ft_std']:.1f})",
                      markup=False, highlight=False, soft_wrap=True)
        if r.stopped_when_steady:
            err.print(f"  stopped when steady, at step {r.n_steps} (t = "
                      f"{r.n_steps * r.dt_s * 1e6:.4g} µs)", markup=False, highlight=False)
        if r.failure_reason:
            err.print(f"  failed: {r.failure_reason}", markup=False, highlight=False,
                      soft_wrap=True)


@app.command()
def sweep(case_file: Path = typer.Argument(..., help="Cutting case file with a [sweep] grid."),
          out: Path = typer.Option(None, "--out",
                                   help="Directory for results (default results/<case name>)."),
          set_: Optional[List[str]] = typer.Option(None, "--set", help=SET_HELP),
          shard: Optional[str] = typer.Option(None, "--shard",
                                              help="Run only shard K of N (K/N, 1-based): "
                                                   "every N-th grid point from the K-th."),
          batch: int = typer.Option(0, "--batch", min=0,
                                    help="Grid points advanced together in one engine state "
                                         "(0: on a GPU all of this shard's that fit in its "
                                         "memory; on the CPU up to 24 000 particles a batch, "
                                         "a point or more for every two threads)."),
          retry_failed: bool = typer.Option(False, "--retry-failed",
                                            help="Run again the points whose result failed."),
          checkpoint_every: float = typer.Option(300.0, "--checkpoint-every", min=0,
                                                 help=CHECKPOINT_HELP),
          slurm: bool = typer.Option(False, "--slurm",
                                     help="Write a Slurm job array (one task per shard) and a "
                                          "dependent fit job to DIR/slurm instead of running."),
          shards: int = typer.Option(0, "--shards", min=0,
                                     help="Array tasks for --slurm (0: one per grid point)."),
          partition: Optional[str] = typer.Option(None, "--partition", help="Slurm partition."),
          time_limit: Optional[str] = typer.Option(None, "--time",
                                                   help="Slurm time limit per task, "
                                                        "e.g. 04:00:00."),
          gpus_per_task: int = typer.Option(0, "--gpus-per-task", min=0,
                                            help="GPUs per array task (Slurm)."),
          sbatch_option: Optional[List[str]] = typer.Option(
              None, "--sbatch-option", help="Extra #SBATCH line, e.g. --sbatch-option=--qos=long;"
                                            " repeatable."),
          submit: bool = typer.Option(False, "--submit",
                                      help="With --slurm: submit the array and the fit, print "
                                           "the job ids."),
          experiment: Optional[List[str]] = typer.Option(
              None, "--experiment", help="With [[experiments]]: sweep this test's grid (default: "
                                         "every test marked fit = true); repeatable."),
          as_json: bool = typer.Option(False, "--json", help="Print one JSON object on stdout.")):
    """Simulate every (μ0, q) point of the case's grid, one result file per point.

    Points already complete in the output directory are skipped, so a sweep that was stopped
    resumes where it was; shards split the grid between jobs (e.g. a Slurm array: --slurm).
    A case with [[experiments]] sweeps the grid at each fitted test's conditions, into DIR/<test>/.
    """
    case = _load(case_file, set_)
    if case.scene != "orthogonal_cut":
        _fail(f"{case_file}: scene: a sweep needs scene = \"orthogonal_cut\", got "
              f"{case.scene!r}", 2)
    if submit and not slurm:
        _fail("--submit: only with --slurm", 2)
    if slurm:
        _slurm(case, out or Path("results") / case.name, shards, partition, time_limit,
               gpus_per_task, sbatch_option or [], submit, as_json)
        return
    from .experiments import sweep_experiments
    from .sweep import SweepPace, run_sweep
    out = out or Path("results") / case.name
    if experiment and not case.experiments:
        _fail(f"--experiment: {case_file} has no [[experiments]]", 2)

    pace = SweepPace()

    def announce(name, directory):
        return lambda todo, done: _say(pace.plan(name, directory, todo, done))

    def on_batch(results):
        _print_results(results)
        if (line := pace.after(len(results))) is not None:
            _say(line)
    with _exit_codes(case_file), _progress(as_json) as progress:
        options = dict(shard=shard, batch=batch, retry_failed=retry_failed, progress=progress,
                       on_batch=on_batch, checkpoint_every_s=checkpoint_every or None,
                       say=_say)
        if case.experiments:
            results, done, elsewhere = sweep_experiments(case, out, experiment, announce,
                                                         **options)
        else:
            results, done, elsewhere = run_sweep(case, out, on_plan=announce(case.name, out),
                                                 **options)
    failed = [r for r in results if r.status != "complete"]
    _say(f"sweep {case.name}: {len(results) - len(failed)} complete, {len(failed)} failed, "
         f"{len(done)} skipped (done before)")
    for r in failed:
        _say(f"  failed {r.name} (μ0 = {r.params['mu0']:g}, q = {r.params['q']:g}): "
             f"{r.failure_reason}")
    for index, who in sorted(elsewhere.items()):
        _say(f"  point {index} left alone: another sweep is running it ({who})")
    if as_json:
        print(json.dumps({"out": str(out), "run": [r.summary() for r in results],
                          "skipped": len(done), "elsewhere": sorted(elsewhere),
                          "failed": [r.name for r in results if r.status != "complete"]}))
    raise typer.Exit(1 if any(r.status != "complete" for r in results) else 0)


def _slurm(case, out, shards, partition, time_limit, gpus_per_task, extra, submit, as_json):
    from .slurm import submit as submit_job, write_scripts
    from .sweep import grid_points
    n = shards or len(grid_points(case))
    job = write_scripts(case, out, n, partition, time_limit, gpus_per_task, extra=extra)
    _say(f"wrote {job.sweep_script} (array of {n} task(s)) and {job.fit_script}")
    if submit:
        with _exit_codes():
            submit_job(job)
        _say(f"submitted: sweep array job {job.sweep_job}, fit job {job.fit_job} "
             f"(after the array) → {out}")
    else:
        _say(f"submit with: jid=$(sbatch --parsable {job.sweep_script}) && "
             f"sbatch --dependency=afterany:$jid {job.fit_script}")
    if as_json:
        print(json.dumps({"sweep_script": str(job.sweep_script),
                          "fit_script": str(job.fit_script), "shards": n,
                          "sweep_job": job.sweep_job, "fit_job": job.fit_job}))


@app.command()
def fit(result_dir: Path = typer.Argument(..., help="Directory written by `sphcut sweep`."),
        verify: bool = typer.Option(False, "--verify",
                                    help="Re-simulate at the optimum and report its errors."),
        experiment: Optional[List[str]] = typer.Option(
            None, "--experiment", help="Of a sweep of [[experiments]]: fit these tests jointly "
                                       "(default: all those swept as fitted); repeatable."),
        as_json: bool = typer.Option(False, "--json", help="Print one JSON object on stdout.")):
    """Fit the cubic-spline error surface of a sweep and report the optimal μ0 and q.

    Writes DIR/fit.json, DIR/fit-surface.png (the error surface with the samples and the optimum)
    and DIR/fit-forces.png (force histories, measured against simulated). Of a sweep of several
    tests, the joint fit: DIR/fit.json (or DIR/fit-<A>+<B>.json for the tests named) and its
    surface, each test's residuals printed.
    """
    if not result_dir.is_dir():
        _fail(f"{result_dir}: no such directory", 2)
    from .identify.fit import fit_directory
    from .identify.joint import fit_experiments, is_experiments_directory
    from .identify.report import report_lines, test_lines, verification_line
    from .sweep import verify_optimum
    from .plots import fit_forces_plot, fit_plot
    if is_experiments_directory(result_dir):
        if verify:
            _fail("--verify: not for a joint fit (verify one test: sphcut fit DIR/<test> "
                  "--verify)", 2)
        with _exit_codes():
            body = fit_experiments(result_dir, experiment)
        for line in report_lines(body) + test_lines(body):
            _say(line)
        out = Path(body["file"])
        plot = fit_plot(body, out.with_name(out.stem + "-surface.png"))
        _say(f"→ {out}, {plot}")
        if as_json:
            print(json.dumps(body))
        return
    if experiment:
        _fail(f"--experiment: {result_dir} is not a sweep of [[experiments]]", 2)
    with _exit_codes():
        body = fit_directory(result_dir)
    for line in report_lines(body):
        _say(line)
    if verify:
        with _exit_codes(result_dir), _progress(as_json) as progress:
            v = verify_optimum(result_dir, body, progress)
        _say(verification_line(v))
    plots = [fit_plot(body, result_dir / "fit-surface.png"),
             fit_forces_plot(result_dir, body, result_dir / "fit-forces.png")]
    _say(f"→ {result_dir / 'fit.json'}, " + ", ".join(str(p) for p in plots))
    if as_json:
        print(json.dumps(body))
    if verify and body["verify"]["status"] != "complete":
        raise typer.Exit(1)


def _say(text):
    err.print(text, markup=False, highlight=False, soft_wrap=True)


@app.command()
def bench(suite: str = typer.Option("quick", "--suite",
                                    help="quick (minutes on 2 cores), full (the paper's case at "
                                         "growing resolution), tiny (seconds, for tests)."),
          engine: str = typer.Option("cpu", "--engine", help="cpu or cuda (cuda also times "
                                                             "the CPU, for the speedup)."),
          out: Path = typer.Option(Path("bench"), "--out", help="Directory for bench.json "
                                                                "and the charts."),
          peer: bool = typer.Option(True, "--peer/--no-peer",
                                    help="Run PySPH's rings beside sphcut's when PySPH is "
                                         "installed."),
          as_json: bool = typer.Option(False, "--json", help="Print one JSON object on stdout.")):
    """Chart speed against size, accuracy against cost, and where the methods fail.

    Writes DIR/bench.json and DIR/bench-speed.png, bench-accuracy.png (error against wall time,
    Pareto front marked), bench-stability.png (which settings the health checks stop) and
    bench-forces.png (the cut's steady forces against dx, both returns, extrapolated).
    """
    from .bench.suites import SUITES
    if suite not in SUITES:
        _fail(f"--suite: one of {sorted(SUITES)}, got {suite!r}", 2)
    if engine not in ("cpu", "cuda"):
        _fail(f"--engine: cpu or cuda, got {engine!r}", 2)
    from .bench.charts import all_charts
    from .bench.runner import run_suite
    with _exit_codes():
        body = run_suite(suite, engine, say=_say, peer=peer)
    body["command"] = (f"sphcut bench --suite {suite} --engine {engine} --out {out}"
                       f"{'' if peer else ' --no-peer'}")
    out.mkdir(parents=True, exist_ok=True)
    from .results.atomic import write_text_atomic
    path = write_text_atomic(out / "bench.json", json.dumps(body, indent=1, default=float))
    charts = all_charts(body, out)
    _say(f"bench {suite} in {body['total_s']:.0f} s → {path}, " + ", ".join(map(str, charts)))
    if as_json:
        print(json.dumps(body, default=float))


class _progress:
    """Rich progress bar on a terminal; on a log (batch jobs) one line per 10 % with the ETA."""

    def __init__(self, quiet):
        self.bar_wanted = err.is_terminal and not quiet

    def __enter__(self):
        if not self.bar_wanted:
            return _LogProgress()
        from rich.progress import BarColumn, Progress, TimeRemainingColumn
        self.bar = Progress("[progress.description]{task.description}", BarColumn(),
                            "{task.percentage:>3.0f}%", TimeRemainingColumn(), console=err)
        self.bar.__enter__()
        self.task = None

        def update(step, total):
            if self.task is None or step < self.last:
                self.task = self.bar.add_task("steps", total=total)
            self.last = step
            self.bar.update(self.task, completed=step)
        self.last = 0
        return update

    def __exit__(self, *exc):
        if self.bar_wanted:
            self.bar.__exit__(*exc)
        return False


class _LogProgress:
    def __init__(self):
        self.next, self.t0 = 0.1, None

    def __call__(self, step, total):
        now = time.monotonic()
        if self.t0 is None or step < self.last:       # a new run (next batch)
            self.t0, self.next = now, 0.1
        self.last = step
        if step >= self.next * total:
            left = (now - self.t0) * (total - step) / max(step, 1)
            err.print(f"  step {step}/{total} ({100 * step / total:.0f} %), "
                      f"about {left / 60:.1f} min left", markup=False, highlight=False)
            while self.next * total <= step:
                self.next += 0.1


if __name__ == "__main__":
    app()


from .cli_predict import predict  # noqa: E402  (below: it uses this module's helpers)

app.command()(predict)
