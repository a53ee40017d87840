"""The joint fit of several measured tests, on synthetic two-condition surfaces whose truth is
known: one condition alone leaves a line of (μ0, q); two conditions that see different
combinations of μ0 and q pin both. And the joint fit read from sweep directories."""
import json

import numpy as np
import pytest

from sphcut_cli.identify.fit import fit_directory
from sphcut_cli.identify.joint import fit_experiments
from sphcut_cli.identify.surface import DELTA_CHI2_68, Measurement, fit_measurements
from tests.identify.test_fit import MU0, Q, write_sweep

TRUTH = (0.9, 3.0)


def condition(tilt, fc0, ft0, sigma, seed):
    """Forces that depend on μ0 + tilt·q only (each condition sees one combination), plus
    Gaussian scatter σ [N/mm]; and the forces at the truth (the 'measurement')."""
    M, QQ = np.meshgrid(MU0, Q, indexing="ij")
    rng = np.random.default_rng(seed)
    s = M + tilt * QQ
    Fc = fc0 + 30 * s + rng.normal(0, sigma, s.shape)
    Ft = ft0 + 40 * s + rng.normal(0, sigma, s.shape)
    s_true = TRUTH[0] + tilt * TRUTH[1]
    return Fc, Ft, fc0 + 30 * s_true, ft0 + 40 * s_true


FAST = condition(+0.1, 140.0, 60.0, 0.5, seed=5)    # a fast cut: μ0 + 0.1 q
SLOW = condition(-0.1, 170.0, 90.0, 0.5, seed=6)    # a slow one:  μ0 − 0.1 q


def measurement(name, c, u=(1.0, 1.0)):
    return Measurement(name, c[0], c[1], c[2], c[3], u)


def test_one_condition_leaves_the_line_its_forces_see():
    opt, _ = fit_measurements(MU0, Q, [measurement("fast", FAST)])
    # every q has a μ0 on the line μ0 + 0.1 q = 1.2 within the grid: q is not identified
    assert np.ptp(opt.weighted_q_interval) > 0.5 * (Q[-1] - Q[0])
    assert opt.weighted_mu0 + 0.1 * opt.weighted_q == pytest.approx(1.2, abs=0.03)


def test_two_conditions_pin_both_constants_at_the_truth():
    opt, _ = fit_measurements(MU0, Q, [measurement("fast", FAST), measurement("slow", SLOW)])
    # the lines μ0 + 0.1 q = 1.2 and μ0 − 0.1 q = 0.6 cross at (0.9, 3.0)
    assert opt.weighted_mu0 == pytest.approx(TRUTH[0], abs=0.03)
    assert opt.weighted_q == pytest.approx(TRUTH[1], abs=0.3)
    (m0, m1), (q0, q1) = opt.weighted_mu0_interval, opt.weighted_q_interval
    assert m0 <= TRUTH[0] <= m1 and q0 <= TRUTH[1] <= q1
    assert q1 - q0 < 0.25 * (Q[-1] - Q[0])
    # the δF̂ of two tests is their RMS, zero only where both are: its minimum is the crossing
    assert opt.mu0 == pytest.approx(TRUTH[0], abs=0.05)
    assert opt.q == pytest.approx(TRUTH[1], abs=0.5)
    # χ² is the sum of each test's two squared pulls, at the optimum reported
    pulls = [t[f"pull_{k}"] for t in opt.tests for k in ("Fc", "Ft")]
    assert opt.chi2_min == pytest.approx(sum(p ** 2 for p in pulls), rel=1e-9)
    assert opt.chi2_min < 2 * DELTA_CHI2_68     # the planted truth fits within its scatter


def test_one_test_through_the_joint_path_is_the_single_fit():
    from sphcut_cli.identify.surface import fit_surface
    single, _ = fit_surface(MU0, Q, FAST[0], FAST[1], FAST[2], FAST[3], uncertainty=(1.0, 1.0))
    joint, _ = fit_measurements(MU0, Q, [measurement("fast", FAST)])
    assert (joint.mu0, joint.q, joint.weighted_mu0, joint.weighted_q) == \
        (single.mu0, single.q, single.weighted_mu0, single.weighted_q)


def write_experiments(tmp_path, conditions, fitted):
    index = {"case_name": "c", "mu0": MU0, "q": Q, "experiments": []}
    for name, c in conditions.items():
        (tmp_path / name).mkdir()
        write_sweep(tmp_path / name, c[0], c[1])
        manifest = json.loads((tmp_path / name / "manifest.json").read_text())
        manifest["experiment"] = {"Fc_N_per_mm": c[2], "Ft_N_per_mm": c[3],
                                  "Fc_uncertainty_N_per_mm": 1.0, "Ft_uncertainty_N_per_mm": 1.0}
        (tmp_path / name / "manifest.json").write_text(json.dumps(manifest))
        index["experiments"].append({"name": name, "Fc_N_per_mm": c[2], "Ft_N_per_mm": c[3],
                                     "Fc_uncertainty_N_per_mm": 1.0,
                                     "Ft_uncertainty_N_per_mm": 1.0, "fit": name in fitted,
                                     "dir": name})
    (tmp_path / "experiments.json").write_text(json.dumps(index))


def test_fit_of_an_experiments_directory_fits_the_fitted_tests_jointly(tmp_path):
    write_experiments(tmp_path, {"fast": FAST, "slow": SLOW}, fitted={"fast", "slow"})
    body = fit_experiments(tmp_path)
    assert body["experiments"] == ["fast", "slow"] and body["file"].endswith("fit.json")
    assert body["weighted_mu0"] == pytest.approx(TRUTH[0], abs=0.03)
    assert [t["name"] for t in body["tests"]] == ["fast", "slow"]
    # one test named: the single fit of its own sweep directory, written beside as fit-<test>
    alone = fit_experiments(tmp_path, ["fast"])
    assert alone["file"].endswith("fit-fast.json")
    single = fit_directory(tmp_path / "fast")
    assert (alone["weighted_mu0"], alone["weighted_q"]) == \
        (single["weighted_mu0"], single["weighted_q"])


def test_fit_of_a_test_never_swept_is_a_one_line_error(tmp_path):
    from sphcut_cli.identify.fit import FitError
    write_experiments(tmp_path, {"fast": FAST}, fitted={"fast"})
    index = json.loads((tmp_path / "experiments.json").read_text())
    index["experiments"].append({"name": "slow", "Fc_N_per_mm": 1.0, "Ft_N_per_mm": 1.0})
    (tmp_path / "experiments.json").write_text(json.dumps(index))
    with pytest.raises(FitError, match="slow: its grid was not swept"):
        fit_experiments(tmp_path, ["fast", "slow"])
    with pytest.raises(FitError, match="no such test"):
        fit_experiments(tmp_path, ["medium"])
