"""`sphcut fit DIR`: read a sweep's manifest and result files, take each point's steady forces,
fit the spline error surface and write DIR/fit.json (atomically)."""
import json
from pathlib import Path

import numpy as np

from ..results.atomic import write_text_atomic
from ..results.h5 import read_result
from .steady import steady_forces
from .surface import QUERY_POINTS, fit_surface, relative_errors


class FitError(Exception):
    """A sweep directory that cannot be fitted: one line."""


def load_sweep(result_dir):
    """(manifest, {index: (attrs, steady forces)}) of a sweep directory."""
    result_dir = Path(result_dir)
    path = result_dir / "manifest.json"
    if not path.exists():
        raise FitError(f"{result_dir}: not a sweep directory (no manifest.json; "
                       f"run `sphcut sweep` into it first)")
    try:
        manifest = json.loads(path.read_text())
    except json.JSONDecodeError as e:
        raise FitError(f"{path}: malformed manifest: {e}") from None
    named = (manifest.get("experiment") or {}).get("steady_start_us")
    points = {}
    for p in manifest["points"]:
        f = result_dir / p["file"]
        if not f.exists():
            continue
        attrs, hist, _ = read_result(f)
        if attrs.get("case_hash") != manifest["case_hash"]:
            raise FitError(f"{f}: belongs to another case (case_hash {attrs.get('case_hash')} "
                           f"≠ {manifest['case_hash']} in the manifest)")
        ok = attrs.get("status") == "complete" and len(hist["time"]) > 0
        forces = (steady_forces(hist, None if named is None else named * 1e-6,
                                attrs.get("planned_end_s")) if ok else None)
        points[p["index"]] = (attrs, forces)
    return manifest, points


def fit_directory(result_dir, query_points=QUERY_POINTS):
    """Fit a sweep (failed or missing points excluded and named); returns the fit.json body
    (also written to DIR/fit.json)."""
    manifest, results = load_sweep(result_dir)
    if manifest.get("experiment") is None:
        raise FitError(f"{result_dir}: experiment: the case has no [experiment] forces to fit to")
    exp = manifest["experiment"]
    Fc_exp, Ft_exp = exp["Fc_N_per_mm"], exp["Ft_N_per_mm"]
    mu0, q = manifest["mu0"], manifest["q"]
    Fc = np.zeros((len(mu0), len(q)))
    Ft = np.zeros_like(Fc)
    valid = np.zeros(Fc.shape, bool)
    table, excluded = [], []
    for p in manifest["points"]:
        i, j = divmod(p["index"], len(q))
        row = dict(index=p["index"], mu0=p["mu0"], q=p["q"], file=p["file"])
        if p["index"] not in results:
            excluded.append(dict(row, status="missing", reason="no result file"))
            continue
        attrs, f = results[p["index"]]
        if f is None:
            excluded.append(dict(row, status=attrs.get("status"),
                                 reason=attrs.get("failure_reason", "")))
            continue
        Fc[i, j], Ft[i, j], valid[i, j] = f["Fc"], f["Ft"], True
        dfc, dft, df = relative_errors(f["Fc"], f["Ft"], Fc_exp, Ft_exp)
        table.append(dict(row, Fc=f["Fc"], Ft=f["Ft"], Fc_std=f["Fc_std"], Ft_std=f["Ft_std"],
                          Fc_sem=f["Fc_sem"], Ft_sem=f["Ft_sem"],
                          err_Fc=float(dfc), err_Ft=float(dft), err_F=float(df),
                          window_start_s=f["window_start_s"], window_end_s=f["window_end_s"],
                          window=f["window"]))
    try:
        opt, _ = fit_surface(mu0, q, Fc, Ft, Fc_exp, Ft_exp, valid, query_points,
                             (exp.get("Fc_uncertainty_N_per_mm", 0.0),
                              exp.get("Ft_uncertainty_N_per_mm", 0.0)))
    except ValueError as e:
        raise FitError(f"{result_dir}: {e} ({len(excluded)} of {len(manifest['points'])} "
                       f"grid points missing or failed; run the sweep again to resume)") from None
    body = dict(vars(opt))
    body.update(case_name=manifest["case_name"], case_hash=manifest["case_hash"],
                experiment=exp, mu0_grid=mu0, q_grid=q, query_points=query_points,
                method=f"{opt.interpolation} of δF̂ (Eq. 17): {query_points} query points per "
                       f"dimension, then L-BFGS-B on the same surface",
                points=table, excluded=excluded)
    write_fit(result_dir, body)
    return body


def write_fit(result_dir, body):
    """DIR/fit.json, atomically."""
    return write_text_atomic(Path(result_dir) / "fit.json", json.dumps(body, indent=1))
