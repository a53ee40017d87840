"""`sphcut predict CASE --law FIT.json`: the case's measured tests run at an identified law, their
predicted forces set beside the measured ones, with the band that the law's 68 % region gives.

A law is the (μ0, q) of a fit.json: the weighted fit's (the default; its region is Δχ² ≤ 2.30)
or the δF̂ spline's (its region: δF̂ within the forces' scatter of the minimum). The band of a
test is the span of its forces at the law and at the four corners of the region's box, all five
advanced in one batch; without --band the law's point alone is run. Each run is a file in
DIR/<test>/, kept: a prediction run again skips the runs already complete. No numerics here.
"""
import json
from pathlib import Path

import numpy as np

from .case.load import simulated_toml
from .experiments import chosen, test_record
from .results.atomic import write_text_atomic
from .results.h5 import case_hash, read_result
from .sweep import Point, SweepError, existing_status

PREDICTION = "prediction.json"


def law_of(body, estimate="weighted"):
    """(μ0, q, ((μ0 low, high), (q low, high)) or None, a line naming the law) of a fit body."""
    if estimate == "weighted":
        if body.get("weighted_mu0") is None:
            raise SweepError("--estimate weighted: the fit has no weighted fit (too few grid "
                             "points for a scatter estimate); use --estimate spline")
        mu0, q = body["weighted_mu0"], body["weighted_q"]
        region = (body["weighted_mu0_interval"], body["weighted_q_interval"])
        what = "weighted fit, 68 % region Δχ² ≤ 2.30"
    elif estimate == "spline":
        mu0, q = body["mu0"], body["q"]
        region = (body["mu0_interval"], body["q_interval"]) if body.get("mu0_interval") else None
        what = "δF̂ spline, region δF̂ within the forces' scatter"
    else:
        raise SweepError(f"--estimate: one of weighted, spline, got {estimate!r}")
    line = f"μ0 = {mu0:.4g}, q = {q:.4g} ({what}) of {body['case_name']}"
    return float(mu0), float(q), region, line


def band_points(mu0, q, region):
    """The law first, then the corners of its region's box (those not equal to it)."""
    points = [(mu0, q)]
    if region is not None:
        (m0, m1), (q0, q1) = region
        points += [c for c in ((m0, q0), (m0, q1), (m1, q0), (m1, q1)) if c not in points]
    return [(float(m), float(v)) for m, v in points]


def read_forces(path, case):
    """The steady forces of a complete result file (as run_case gives them)."""
    from .identify.steady import steady_forces
    attrs, hist, _ = read_result(path)
    return steady_forces(hist, case.steady_start_s(), attrs.get("planned_end_s"))


def run_test(case, out_dir, points, progress=None, plots=False, checkpoint_every_s=300.0):
    """[(μ0, q, status, steady forces or None, file, reason)] of each point of one test's case,
    running in one batch those not complete in out_dir."""
    from .simulate import run_case
    out_dir = Path(out_dir)
    digest = case_hash(simulated_toml(case))
    names = [f"{case.name}_mu0-{m:.6g}_q-{q:.6g}" for m, q in points]
    paths = [out_dir / f"{n}.h5" for n in names]
    todo = [k for k, (p, (m, q)) in enumerate(zip(paths, points))
            if existing_status(p, digest, Point(k, m, q)) != "complete"]
    ran = {}
    if todo:
        results = run_case(case, out_dir, progress=progress, plots=plots,
                           points=[points[k] for k in todo], names=[names[k] for k in todo],
                           checkpoint_every_s=checkpoint_every_s, stop_when_steady=True)
        ran = dict(zip(todo, results))
    out = []
    for k, ((m, q), path) in enumerate(zip(points, paths)):
        if k in ran:
            r = ran[k]
            ok = r.status == "complete" and r.forces is not None
            out.append((m, q, r.status, r.forces if ok else None, str(path), r.failure_reason))
        else:
            out.append((m, q, "complete", read_forces(path, case), str(path), ""))
    return out


def predict(case, fit_body, out_dir, names=None, estimate="weighted", band=False,
            progress=None, plots=False, checkpoint_every_s=300.0):
    """Run the chosen tests of the case (all of [[experiments]], or the case's own cut with its
    [experiment]) at the fit's law; write DIR/prediction.json and return its body."""
    mu0, q, region, law_line = law_of(fit_body, estimate)
    if case.experiments:
        tests = [(e.name, case.for_experiment(e), test_record(e))
                 for e in chosen(case, names, fitted_only=False)]
    elif case.experiment is not None:
        tests = [(case.name, case, dict(name=case.name, speed_m_per_min=case.cut.speed_m_per_min,
                                        depth_mm=case.cut.depth_mm,
                                        edge_radius_mm=case.tool.edge_radius_mm,
                                        **case.experiment.model_dump(exclude_none=True)))]
    else:
        raise SweepError("experiment: the case has no measured forces ([experiment] or "
                         "[[experiments]]) to predict")
    points = band_points(mu0, q, region) if band else [(mu0, q)]
    fitted_to = fit_body.get("experiments") or [fit_body.get("case_name")]
    rows = []
    for name, sub, record in tests:
        runs = run_test(sub, Path(out_dir) / name, points, progress, plots, checkpoint_every_s)
        rows.append(prediction_row(name, record, runs,
                                   name in fitted_to or sub.name in fitted_to))
    body = dict(law=dict(mu0=mu0, q=q, estimate=estimate, region=region, line=law_line,
                         fit_case=fit_body.get("case_name"), fitted_to=fitted_to),
                band=band, points=points, tests=rows)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out_dir / PREDICTION, json.dumps(body, indent=1))
    return body


def prediction_row(name, record, runs, fitted):
    """One test's line: measured and predicted forces, signed relative deviations, the pulls
    (F − F_exp)/√(u² + sem²) and the band over the runs that completed."""
    m, q, status, f, path, reason = runs[0]
    row = dict(record, name=name, fitted=fitted, status=status, file=path,
               failure_reason=reason)
    if f is None:
        return row
    for k in ("Fc", "Ft"):
        exp, u = record[f"{k}_N_per_mm"], record.get(f"{k}_uncertainty_N_per_mm", 0.0)
        sigma = float(np.hypot(u, f[f"{k}_sem"]))
        row.update({k: f[k], f"{k}_sem": f[f"{k}_sem"], f"dev_{k}": (f[k] - exp) / exp,
                    f"pull_{k}": (f[k] - exp) / sigma if sigma > 0 else None})
        done = [r[3][k] for r in runs if r[3] is not None]
        row[f"{k}_band"] = (float(min(done)), float(max(done)))
    row["band_runs"] = [dict(mu0=r[0], q=r[1], status=r[2],
                             Fc=None if r[3] is None else r[3]["Fc"],
                             Ft=None if r[3] is None else r[3]["Ft"]) for r in runs]
    return row
