"""`sphcut fit DIR`: read a sweep's manifest and result files, take each point's steady forces,
fit the spline error surface and write DIR/fit.json (atomically)."""
import json
import os
from pathlib import Path

import numpy as np

from ..results.h5 import read_result
from .steady import SETTLE_FRACTION, steady_forces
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
    points = {}
    for p in manifest["points"]:
        f = result_dir / p["file"]
        if not f.exists():
            continue
        attrs, hist, _ = read_result(f)
        if attrs.get("case_hash") != manifest["case_hash"]:
            raise FitError(f"{f}: belongs to another case (case_hash {attrs.get('case_hash')} "
                           f"≠ {manifest['case_hash']} in the manifest)")
        points[p["index"]] = (attrs, steady_forces(hist) if len(hist["time"]) else None)
    return manifest, points


def fit_directory(result_dir, query_points=QUERY_POINTS):
    """Fit a complete sweep; returns the fit.json body (also written to DIR/fit.json)."""
    manifest, results = load_sweep(result_dir)
    if manifest.get("experiment") is None:
        raise FitError(f"{result_dir}: experiment: the case has no [experiment] forces to fit to")
    exp = manifest["experiment"]
    Fc_exp, Ft_exp = exp["Fc_N_per_mm"], exp["Ft_N_per_mm"]
    mu0, q = manifest["mu0"], manifest["q"]
    missing = [p for p in manifest["points"] if p["index"] not in results
               or results[p["index"]][0].get("status") != "complete"]
    if missing:
        names = ", ".join(f"(μ0 = {p['mu0']:g}, q = {p['q']:g}): "
                          f"{results[p['index']][0].get('status') if p['index'] in results else 'missing'}"
                          for p in missing[:3])
        more = f" and {len(missing) - 3} more" if len(missing) > 3 else ""
        raise FitError(f"{result_dir}: {len(missing)} of {len(manifest['points'])} grid points "
                       f"are not complete — {names}{more}; run the sweep again to resume")
    Fc = np.zeros((len(mu0), len(q)))
    Ft = np.zeros_like(Fc)
    table = []
    for p in manifest["points"]:
        i, j = divmod(p["index"], len(q))
        f = results[p["index"]][1]
        Fc[i, j], Ft[i, j] = f["Fc"], f["Ft"]
        dfc, dft, df = relative_errors(f["Fc"], f["Ft"], Fc_exp, Ft_exp)
        table.append(dict(index=p["index"], mu0=p["mu0"], q=p["q"], file=p["file"],
                          Fc=f["Fc"], Ft=f["Ft"], Fc_std=f["Fc_std"], Ft_std=f["Ft_std"],
                          err_Fc=float(dfc), err_Ft=float(dft), err_F=float(df)))
    opt, _ = fit_surface(mu0, q, Fc, Ft, Fc_exp, Ft_exp, query_points)
    body = dict(vars(opt))
    body.update(case_name=manifest["case_name"], case_hash=manifest["case_hash"],
                experiment=exp, mu0_grid=mu0, q_grid=q, query_points=query_points,
                method="bicubic interpolating spline of δF̂ (Eq. 17), query grid then L-BFGS-B",
                steady_window=f"after {SETTLE_FRACTION:.0%} of the simulated time", points=table)
    out = Path(result_dir) / "fit.json"
    tmp = out.with_name(f".fit.json.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(body, indent=1))
    os.replace(tmp, out)
    return body
