"""`sphcut fit DIR` of a case with several measured tests: read DIR/experiments.json and each
fitted test's sweep directory, fit them jointly (identify.surface.fit_measurements) and write the
fit to DIR/fit.json, or DIR/fit-<A>+<B>.json for a chosen subset of the tests."""
import json
from pathlib import Path

import numpy as np

from ..results.atomic import write_text_atomic
from .fit import FitError, load_sweep
from .surface import QUERY_POINTS, Measurement, fit_measurements, relative_errors

INDEX = "experiments.json"


def is_experiments_directory(result_dir):
    return (Path(result_dir) / INDEX).exists()


def fit_name(names, all_fitted):
    """The fit's file name: fit.json for the tests the case marks fitted, else one naming them."""
    return "fit.json" if all_fitted else f"fit-{'+'.join(names)}.json"


def grid_forces(result_dir, grid):
    """(Fc, Ft, valid, excluded rows) of one test's sweep directory on the grid (mu0, q)."""
    manifest, results = load_sweep(result_dir)
    if [manifest["mu0"], manifest["q"]] != [list(grid[0]), list(grid[1])]:
        raise FitError(f"{result_dir}: its grid (μ0 {manifest['mu0']}, q {manifest['q']}) is "
                       f"not the case's (μ0 {list(grid[0])}, q {list(grid[1])}); sweep it again")
    shape = (len(grid[0]), len(grid[1]))
    Fc, Ft, valid = np.zeros(shape), np.zeros(shape), np.zeros(shape, bool)
    excluded = []
    for p in manifest["points"]:
        i, j = divmod(p["index"], shape[1])
        row = dict(index=p["index"], mu0=p["mu0"], q=p["q"], file=p["file"])
        if p["index"] not in results:
            excluded.append(dict(row, status="missing", reason="no result file"))
        elif results[p["index"]][1] is None:
            attrs = results[p["index"]][0]
            excluded.append(dict(row, status=attrs.get("status"),
                                 reason=attrs.get("failure_reason", "")))
        else:
            f = results[p["index"]][1]
            Fc[i, j], Ft[i, j], valid[i, j] = f["Fc"], f["Ft"], True
    return Fc, Ft, valid, excluded


def fit_experiments(result_dir, names=None, query_points=QUERY_POINTS):
    """Fit the chosen tests of an experiments directory jointly (all those swept as fitted when
    names is None); returns the fit body (also written to DIR/fit*.json)."""
    result_dir = Path(result_dir)
    try:
        index = json.loads((result_dir / INDEX).read_text())
    except json.JSONDecodeError as e:
        raise FitError(f"{result_dir / INDEX}: malformed: {e}") from None
    tests = {e["name"]: e for e in index["experiments"]}
    swept = [n for n, e in tests.items() if e.get("dir")]
    fitted = [n for n in swept if tests[n].get("fit", True)]
    names = list(names) if names else fitted
    for n in names:
        if n not in tests:
            raise FitError(f"--experiment {n}: {result_dir / INDEX} has no such test (it has "
                           f"{', '.join(tests)})")
        if n not in swept:
            raise FitError(f"--experiment {n}: its grid was not swept into {result_dir} (sweep "
                           f"it with `sphcut sweep CASE --experiment {n}`)")
    if not names:
        raise FitError(f"{result_dir}: no test's grid is swept there")
    grid = (index["mu0"], index["q"])
    measured, valid, excluded = [], np.ones((len(grid[0]), len(grid[1])), bool), []
    for n in names:
        e = tests[n]
        Fc, Ft, ok, left = grid_forces(result_dir / e["dir"], grid)
        measured.append(Measurement(n, Fc, Ft, e["Fc_N_per_mm"], e["Ft_N_per_mm"],
                                    (e.get("Fc_uncertainty_N_per_mm", 0.0),
                                     e.get("Ft_uncertainty_N_per_mm", 0.0))))
        valid &= ok
        excluded += [dict(x, experiment=n) for x in left]
    try:
        opt, _ = fit_measurements(grid[0], grid[1], measured, valid, query_points)
    except ValueError as err:
        raise FitError(f"{result_dir}: {err} ({len(excluded)} grid point(s) missing or failed "
                       f"over the tests; run the sweep again to resume)") from None
    body = dict(vars(opt))
    errs = np.sqrt(np.mean([relative_errors(m.Fc, m.Ft, m.Fc_exp, m.Ft_exp)[2] ** 2
                            for m in measured], axis=0))
    n_q = len(grid[1])
    points = [dict(index=i * n_q + j, mu0=grid[0][i], q=grid[1][j], err_F=float(errs[i, j]))
              for i in range(len(grid[0])) for j in range(n_q) if valid[i, j]]
    body.update(case_name=f"{index['case_name']} [{' + '.join(names)}]",
                experiments=names, mu0_grid=grid[0], q_grid=grid[1], query_points=query_points,
                method=f"{opt.interpolation} of the tests' root-mean-square δF̂ (Eq. 17): "
                       f"{query_points} query points per dimension, then L-BFGS-B; weighted: "
                       f"χ² summed over every test's Fc and Ft",
                points=points, excluded=excluded)
    path = result_dir / fit_name(names, sorted(names) == sorted(fitted))
    body["file"] = str(path)
    write_text_atomic(path, json.dumps(body, indent=1))
    return body
