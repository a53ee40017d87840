"""The sphcut command line (typer): parse → call → print. No numerics here.

Exit status: 0 success · 1 a simulation failed · 2 bad input (one line naming file and key).
"""
import json
import sys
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

SET_HELP = ("Override a case key, e.g. --set cut.speed_m_per_min=200 or "
            "--set numerics.engine=\"cpu\"; repeatable, typed and checked like the file.")


def _fail(message, code):
    err.print(f"sphcut: {message}", markup=False, highlight=False, soft_wrap=True)
    raise typer.Exit(code)


def _load(case_file, overrides):
    try:
        return load_case(case_file, overrides)
    except CaseError as e:
        _fail(str(e), 2)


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
        as_json: bool = typer.Option(False, "--json", help="Print one JSON object on stdout.")):
    """Simulate one case (a cut, or a validation scene) and write its HDF5 result file.

    For a cutting case the result holds the cutting force Fc and thrust force Ft (N/mm) as
    interval averages over time, energies, and field snapshots (plastic strain, temperature…).
    """
    case = _load(case_file, set_)
    if print_case:
        sys.stdout.write(case_to_toml(case))
        raise typer.Exit(0)
    from .errors import Unavailable
    from .simulate import run_case
    try:
        with _progress(as_json) as progress:
            results = run_case(case, out, progress=progress)
    except Unavailable as e:
        _fail(f"{case_file}: {e}", 2)
    failed = [r for r in results if r.status != "complete"]
    if as_json:
        body = results[0].summary() if len(results) == 1 else [r.summary() for r in results]
        print(json.dumps(body))
    for r in results:
        line = f"{r.name}: {r.status}, {r.n_particles} particles, {r.n_steps} steps, " \
               f"{r.wall_time_s:.1f} s, {r.particle_steps_per_s:.3g} particle-steps/s → {r.path}"
        err.print(line, markup=False, highlight=False, soft_wrap=True)
        if r.forces:
            f = r.forces
            err.print(f"  steady forces (t > {f['window_start_s'] * 1e6:.3g} µs): "
                      f"Fc = {f['Fc']:.1f} ± {f['Fc_std']:.1f} N/mm, "
                      f"Ft = {f['Ft']:.1f} ± {f['Ft_std']:.1f} N/mm",
                      markup=False, highlight=False, soft_wrap=True)
        if r.failure_reason:
            err.print(f"  failed: {r.failure_reason}", markup=False, highlight=False,
                      soft_wrap=True)
    raise typer.Exit(1 if failed else 0)


@app.command()
def sweep(case_file: Path = typer.Argument(..., help="Cutting case file with a [sweep] grid."),
          out: Path = typer.Option(Path("results"), "--out", help="Directory for results."),
          set_: Optional[List[str]] = typer.Option(None, "--set", help=SET_HELP),
          shard: Optional[str] = typer.Option(None, "--shard", help="Run slice K of N: K/N."),
          as_json: bool = typer.Option(False, "--json", help="Print one JSON object on stdout.")):
    """Simulate every (μ0, q) point of the case's grid, one result file per point."""
    case = _load(case_file, set_)
    if case.scene != "orthogonal_cut":
        _fail(f"{case_file}: scene: a sweep needs scene = \"orthogonal_cut\", got "
              f"{case.scene!r}", 2)
    _fail("sweep: the batched μ0–q sweep has not landed yet (issue #5); the case is valid, "
          "run single points with `sphcut run`", 2)


@app.command()
def fit(result_dir: Path = typer.Argument(..., help="Directory written by `sphcut sweep`."),
        as_json: bool = typer.Option(False, "--json", help="Print one JSON object on stdout.")):
    """Fit the cubic-spline error surface of a sweep and report the optimal μ0 and q."""
    if not result_dir.is_dir():
        _fail(f"{result_dir}: no such directory", 2)
    _fail("fit: the spline identification has not landed yet (issue #5)", 2)


@app.command()
def bench(out: Path = typer.Option(Path("bench"), "--out", help="Directory for bench.json."),
          as_json: bool = typer.Option(False, "--json", help="Print one JSON object on stdout.")):
    """Measure speed (particle-steps per second) and accuracy against exact answers."""
    _fail("bench: the benchmark suite has not landed yet (issue #8)", 2)


class _progress:
    """Rich progress bar on stderr (silent when stderr is not a terminal)."""

    def __init__(self, quiet):
        self.quiet = quiet or not err.is_terminal

    def __enter__(self):
        if self.quiet:
            return None
        from rich.progress import BarColumn, Progress, TimeRemainingColumn
        self.bar = Progress("[progress.description]{task.description}", BarColumn(),
                            "{task.percentage:>3.0f}%", TimeRemainingColumn(), console=err)
        self.bar.__enter__()
        self.task = None

        def update(step, total):
            if self.task is None:
                self.task = self.bar.add_task("steps", total=total)
            self.bar.update(self.task, completed=step)
        return update

    def __exit__(self, *exc):
        if not self.quiet:
            self.bar.__exit__(*exc)
        return False


if __name__ == "__main__":
    app()
