"""Several measured tests in one case ([[experiments]]): the grid swept at the conditions of each
fitted test, one sweep directory per test (DIR/<test>/, resumable like any sweep), and their index
DIR/experiments.json, which `sphcut fit DIR` reads to fit them jointly. No numerics here.

Each test's grid is its own batch: the tests differ in cutting speed (so in time step and cut
duration) and edge radius, and an engine state holds one tool and one step.
"""
import json
from pathlib import Path

from .case.load import case_to_toml
from .results.atomic import write_text_atomic
from .sweep import SweepError, run_sweep

INDEX = "experiments.json"


def chosen(case, names=None, fitted_only=True):
    """The case's tests named in names (all of them marked fit = true, or all when fitted_only
    is false, where names is None); an unknown name is a one-line error."""
    known = {e.name: e for e in case.experiments}
    if names:
        unknown = [n for n in names if n not in known]
        if unknown:
            raise SweepError(f"--experiment {unknown[0]}: the case has no such test (it has "
                             f"{', '.join(known) or 'no [[experiments]]'})")
        return [known[n] for n in names]
    return [e for e in case.experiments if e.fit or not fitted_only]


def test_record(e, directory=None):
    """A test's conditions and measured forces, as the index and the predictions store them."""
    body = e.model_dump(mode="json", exclude_none=True)
    if directory is not None:
        body["dir"] = directory
    return body


def write_index(out_dir, case, swept):
    """DIR/experiments.json, atomically: the case and every test, with the directory of those
    whose grid is swept."""
    body = {"case_name": case.name, "case_toml": case_to_toml(case),
            "mu0": case.sweep.axis("mu0"), "q": case.sweep.axis("q"),
            "experiments": [test_record(e, e.name if e.name in swept else None)
                            for e in case.experiments]}
    write_text_atomic(Path(out_dir) / INDEX, json.dumps(body, indent=1))


def sweep_experiments(case, out_dir, names=None, announce=None, **sweep_options):
    """run_sweep for each chosen test at its own conditions into DIR/<test>/ (announce(case name,
    directory) gives each sweep's on_plan). Returns (results, {"test/index": status} skipped,
    {"test/index": who} running elsewhere), as run_sweep."""
    tests = chosen(case, names)
    if not tests:
        raise SweepError("experiments: no test is marked fit = true (name them with "
                         "--experiment)")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    write_index(out_dir, case, [e.name for e in tests])
    results, done, elsewhere = [], {}, {}
    for e in tests:
        sub = case.for_experiment(e)
        on_plan = None if announce is None else announce(sub.name, out_dir / e.name)
        r, d, w = run_sweep(sub, out_dir / e.name, on_plan=on_plan, **sweep_options)
        results += r
        done.update({f"{e.name}/{k}": v for k, v in d.items()})
        elsewhere.update({f"{e.name}/{k}": v for k, v in w.items()})
    return results, done, elsewhere
