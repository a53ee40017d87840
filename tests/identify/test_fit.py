"""The identification: Eq. (17) errors, the spline surface's optimum on a surface whose minimum is
known by construction, and `fit` on a sweep directory of result files."""
import json

import numpy as np
import pytest

from sphcut_cli.identify.fit import FitError, fit_directory
from sphcut_cli.identify.steady import steady_forces, steady_start
from sphcut_cli.identify.surface import fit_surface, relative_errors
from sphcut_cli.results.h5 import write_result

MU0 = [0.1, 0.43, 0.77, 1.1, 1.43]      # the paper's grid (method.md §4)
Q = [0.5, 2.0, 3.5, 5.0, 6.5]
FC_EXP, FT_EXP = 157.5, 104.2
MU_STAR, Q_STAR = 0.81, 5.03            # the paper's optimum, between grid samples


def synthetic_forces(mu0, q):
    """Forces whose δF̂ is the quadratic P = 0.1407 + (μ0 − μ*)² + 0.02 (q − q*)², smallest at
    (μ*, q*): δFt = 1.5 % everywhere and δFc = √(P² − δFt²) (14 % at the optimum). A bicubic
    spline reproduces a quadratic exactly, so the optimum is known to the optimiser's tolerance."""
    M, QQ = np.meshgrid(mu0, q, indexing="ij")
    return forces_of_error(0.1407 + (M - MU_STAR) ** 2 + 0.02 * (QQ - Q_STAR) ** 2)


def forces_of_error(P):
    """Fc, Ft whose δF̂ is P (≥ 1.5 %): δFt = 1.5 % everywhere, δFc = √(P² − δFt²)."""
    Fc = FC_EXP * (1 + np.sqrt(P ** 2 - 0.015 ** 2))
    Ft = FT_EXP * (1 + 0.015) * np.ones_like(P)
    return Fc, Ft


def test_eq17_errors_hand_values():
    dfc, dft, df = relative_errors(180.0, 100.0, FC_EXP, FT_EXP)
    assert dfc == pytest.approx(22.5 / 157.5)
    assert dft == pytest.approx(4.2 / 104.2)
    assert df == pytest.approx(np.hypot(22.5 / 157.5, 4.2 / 104.2))


def test_spline_surface_finds_the_optimum_between_the_samples():
    Fc, Ft = synthetic_forces(MU0, Q)
    opt, _ = fit_surface(MU0, Q, Fc, Ft, FC_EXP, FT_EXP)
    assert opt.mu0 == pytest.approx(MU_STAR, abs=1e-4)
    assert opt.q == pytest.approx(Q_STAR, abs=1e-3)
    assert opt.err_F == pytest.approx(0.1407, abs=1e-6)
    assert opt.err_Fc == pytest.approx(0.14, abs=2e-3)
    assert opt.err_Ft == pytest.approx(0.015, abs=1e-9)
    # the best sample is a grid point, away from the optimum: why the spline is needed
    assert (opt.sample_mu0, opt.sample_q) == (0.77, 5.0)
    assert opt.err_F < opt.sample_err_F
    # the paper's answer, the best of 50 query points per dimension, is within a query spacing
    assert abs(opt.query_mu0 - MU_STAR) <= (MU0[-1] - MU0[0]) / 49
    assert abs(opt.query_q - Q_STAR) <= (Q[-1] - Q[0]) / 49


def test_valley_of_a_degenerate_surface_is_the_known_line():
    # δF̂ = 0.05 + (μ0 − 0.9 + 0.08 q)²: every q has its best μ0 on the line μ0 = 0.9 − 0.08 q
    # (what two forces that see one combination of μ0 and q give); a polynomial of degree 2 in
    # each variable, so the bicubic spline holds it exactly
    M, QQ = np.meshgrid(MU0, Q, indexing="ij")
    Fc, Ft = forces_of_error(0.05 + (M - 0.9 + 0.08 * QQ) ** 2)
    opt, _ = fit_surface(MU0, Q, Fc, Ft, FC_EXP, FT_EXP)
    rows = np.array(opt.mu0_given_q)
    np.testing.assert_allclose(rows[:, 0], np.linspace(Q[0], Q[-1], 50))
    np.testing.assert_allclose(rows[:, 1], 0.9 - 0.08 * rows[:, 0], atol=1e-4)
    np.testing.assert_allclose(rows[:, 2], 0.05, atol=1e-8)
    assert opt.mu0 == pytest.approx(0.9 - 0.08 * opt.q, abs=1e-4)   # the optimum is on it too


def test_steady_forces_are_time_weighted_over_the_window():
    t = np.array([1.0, 2.0, 4.0, 10.0])           # interval ends; intervals 1, 1, 2, 6
    h = {"time": t, "Fc": np.array([0.0, 0.0, 10.0, 20.0]), "Ft": np.array([0.0, 5.0, 5.0, 5.0])}
    f = steady_forces(h, start_s=3.0)              # window: t > 3 → the last two rows
    assert f["Fc"] == pytest.approx((2 * 10 + 6 * 20) / 8)
    assert f["Ft"] == pytest.approx(5.0) and f["Ft_std"] == pytest.approx(0.0)


def test_steady_window_waits_for_contact_when_it_comes_after_30_percent():
    t = np.linspace(1.0, 100.0, 100)
    late_contact = np.where(t < 40.0, 0.0, 150.0)
    assert steady_start(t, late_contact) == pytest.approx(40.0)
    early_contact = np.where(t < 5.0, 0.0, 150.0)
    assert steady_start(t, early_contact) == pytest.approx(30.0)      # the paper's 30 %


def write_sweep(tmp_path, Fc, Ft, skip=()):
    points = []
    for i, m in enumerate(MU0):
        for j, q in enumerate(Q):
            k = i * len(Q) + j
            name = f"c_{k:03d}.h5"
            points.append({"index": k, "mu0": m, "q": q, "file": name})
            if k in skip:
                continue
            t = np.linspace(1e-6, 1e-4, 50)
            write_result(tmp_path / name, dict(status="complete", case_hash="abc", mu0=m, q=q),
                         {"time": t, "Fc": np.full(50, Fc[i, j]), "Ft": np.full(50, Ft[i, j])},
                         {"time": "s", "Fc": "N/mm", "Ft": "N/mm"}, [])
    (tmp_path / "manifest.json").write_text(json.dumps(
        {"case_name": "c", "case_hash": "abc", "mu0": MU0, "q": Q, "points": points,
         "experiment": {"Fc_N_per_mm": FC_EXP, "Ft_N_per_mm": FT_EXP}}))


def test_fit_directory_reads_the_sweep_and_writes_fit_json(tmp_path):
    Fc, Ft = synthetic_forces(MU0, Q)
    write_sweep(tmp_path, Fc, Ft)
    body = fit_directory(tmp_path)
    assert body["mu0"] == pytest.approx(MU_STAR, abs=1e-4)
    assert body["q"] == pytest.approx(Q_STAR, abs=1e-3)
    on_disk = json.loads((tmp_path / "fit.json").read_text())
    assert on_disk["mu0"] == body["mu0"] and len(on_disk["points"]) == 25
    for key in ("mu0", "q", "err_Fc", "err_Ft", "err_F"):
        assert key in on_disk


def test_fit_excludes_and_names_a_missing_point(tmp_path):
    Fc, Ft = synthetic_forces(MU0, Q)
    write_sweep(tmp_path, Fc, Ft, skip={7})
    body = fit_directory(tmp_path)
    assert [p["index"] for p in body["excluded"]] == [7]
    assert body["excluded"][0]["status"] == "missing"
    assert "Clough–Tocher" in body["interpolation"] and body["warnings"]
    # a piecewise cubic of the 24 others still finds the optimum near (μ*, q*)
    assert body["mu0"] == pytest.approx(MU_STAR, abs=0.02)
    assert body["q"] == pytest.approx(Q_STAR, abs=0.2)


def test_fit_of_too_few_points_is_a_one_line_error(tmp_path):
    Fc, Ft = synthetic_forces(MU0, Q)
    write_sweep(tmp_path, Fc, Ft, skip=set(range(3, 25)))
    with pytest.raises(FitError) as e:
        fit_directory(tmp_path)
    assert "only 3 grid points" in str(e.value) and "\n" not in str(e.value)


def test_fit_of_points_on_one_line_is_a_one_line_error(tmp_path):
    # a sweep stopped after its first μ0 row: five points, all at μ0 = 0.1
    Fc, Ft = synthetic_forces(MU0, Q)
    write_sweep(tmp_path, Fc, Ft, skip=set(range(5, 25)))
    with pytest.raises(FitError, match="share one μ0 or one q"):
        fit_directory(tmp_path)


def _linear_forces(mu0, q, c, t, sigma, seed=3):
    """Fc = c·(1, μ0, q), Ft = t·(1, μ0, q), plus Gaussian scatter σ [N/mm] (a fixed seed)."""
    M, QQ = np.meshgrid(mu0, q, indexing="ij")
    rng = np.random.default_rng(seed)
    Fc = c[0] + c[1] * M + c[2] * QQ + rng.normal(0, sigma, M.shape)
    Ft = t[0] + t[1] * M + t[2] * QQ + rng.normal(0, sigma, M.shape)
    return Fc, Ft


@pytest.mark.parametrize("sigma", [0.5, 2.0])
def test_force_scatter_estimate_recovers_the_planted_noise(sigma):
    from sphcut_cli.identify.surface import force_scatter
    fine = np.linspace(0.1, 1.4, 8), np.linspace(0.5, 6.5, 8)
    Fc, _ = _linear_forces(*fine, (150, 20, 2), (40, 40, 5), sigma)
    est = force_scatter(*fine, Fc, np.ones(Fc.shape, bool))
    assert 0.6 * sigma < est < 1.4 * sigma    # 64 points, 6 fitted terms: ±30 % by χ²


def test_two_independent_forces_pin_both_constants_in_narrow_intervals():
    c, t, truth = (150, 60, -6), (40, 30, 8), (0.62, 2.7)
    Fc, Ft = _linear_forces(MU0, Q, c, t, 0.3)
    fc, ft = (c[0] + c[1] * truth[0] + c[2] * truth[1], t[0] + t[1] * truth[0] + t[2] * truth[1])
    opt, _ = fit_surface(MU0, Q, Fc, Ft, fc, ft)
    assert opt.mu0_interval[0] <= truth[0] <= opt.mu0_interval[1]
    assert opt.q_interval[0] <= truth[1] <= opt.q_interval[1]
    # a quarter of each axis at most (measured: 14 %; the spline of a cone-shaped δF̂ through
    # scattered samples does not reach zero, so the interval is wider than σ alone would make it)
    assert np.ptp(opt.mu0_interval) < 0.25 * (MU0[-1] - MU0[0])
    assert np.ptp(opt.q_interval) < 0.25 * (Q[-1] - Q[0])


def test_one_informative_force_leaves_a_valley_the_intervals_show():
    # Fc flat and noisy, Ft rising with μ0 and q alike: only 30 μ0 + 8 q is pinned
    c, t, truth = (165, 0, 0), (40, 30, 8), (0.62, 2.7)
    Fc, Ft = _linear_forces(MU0, Q, c, t, 3.0)
    ft = t[0] + t[1] * truth[0] + t[2] * truth[1]
    opt, _ = fit_surface(MU0, Q, Fc, Ft, 165.0, ft)
    assert opt.mu0_interval[0] <= truth[0] <= opt.mu0_interval[1]
    assert opt.q_interval[0] <= truth[1] <= opt.q_interval[1]
    assert np.ptp(opt.q_interval) > 0.5 * (Q[-1] - Q[0])     # q is not identified


def test_weighted_fit_lets_the_informative_force_decide():
    # Fc flat and scattering by 4 N/mm, Ft rising with μ0 (50 N/mm per unit) and barely with q
    # (its contour through the truth drifts by 0.024 in μ0 over the q axis): χ² weighs each force
    # by its own scatter, so μ0 comes from Ft; q stays open
    c, t, truth = (165, 0, 0), (40, 50, 0.2), (0.62, 2.7)
    M, QQ = np.meshgrid(MU0, Q, indexing="ij")
    rng = np.random.default_rng(11)
    Fc = c[0] + rng.normal(0, 4.0, M.shape)
    Ft = t[0] + t[1] * M + t[2] * QQ + rng.normal(0, 0.3, M.shape)
    ft = t[0] + t[1] * truth[0] + t[2] * truth[1]
    opt, _ = fit_surface(MU0, Q, Fc, Ft, 165.0, ft)
    assert opt.sigma_Fc == pytest.approx(4.0, rel=0.5)
    assert opt.sigma_Ft == pytest.approx(0.3, rel=0.5)
    assert opt.weighted_mu0 == pytest.approx(truth[0], abs=0.03)
    assert opt.weighted_mu0_interval[0] <= truth[0] <= opt.weighted_mu0_interval[1]
    assert np.ptp(opt.weighted_mu0_interval) < 0.1
    assert np.ptp(opt.weighted_q_interval) > 0.5 * (Q[-1] - Q[0])   # q is not identified


def test_weighted_fit_adds_the_measurement_uncertainty_in_quadrature():
    Fc, Ft = _linear_forces(MU0, Q, (150, 60, -6), (40, 30, 8), 0.3)
    plain, _ = fit_surface(MU0, Q, Fc, Ft, 170.0, 70.0)
    wide, _ = fit_surface(MU0, Q, Fc, Ft, 170.0, 70.0, uncertainty=(4.0, 3.0))
    assert wide.sigma_Fc == pytest.approx(np.hypot(plain.sigma_Fc, 4.0))
    assert wide.sigma_Ft == pytest.approx(np.hypot(plain.sigma_Ft, 3.0))
    assert np.ptp(wide.weighted_mu0_interval) > np.ptp(plain.weighted_mu0_interval)


def test_weighted_fit_warns_when_no_grid_point_reaches_the_measurement():
    # the measured thrust force lies 15 σ above every simulated one (the demo's situation)
    Fc, Ft = _linear_forces(MU0, Q, (150, 60, -6), (40, 30, 8), 1.0)
    opt, _ = fit_surface(MU0, Q, Fc, Ft, 180.0, Ft.max() + 15.0)
    assert opt.chi2_min > 5.99
    assert any(w.startswith("weighted fit: χ²") for w in opt.warnings)
    fine, _ = fit_surface(MU0, Q, Fc, Ft, 180.0, 100.0)
    assert not any(w.startswith("weighted fit") for w in fine.warnings)
    # and says by how much: 15 N/mm above the largest simulated Ft, by hand
    assert opt.Ft_span == (pytest.approx(Ft.min()), pytest.approx(Ft.max()))
    reach = [w for w in opt.warnings if w.startswith("Ft: the measured")]
    assert len(reach) == 1 and " is 15 N/mm " in reach[0] and "above the largest" in reach[0]
    assert not any(w.startswith(("Fc: the measured", "Ft: the measured")) for w in fine.warnings)


def test_response_surface_holds_a_cubic_exactly_and_falls_back_on_small_grids():
    from sphcut_cli.identify.response import degree_for, response_surface
    M, QQ = np.meshgrid(MU0, Q, indexing="ij")
    cubic = lambda m, q: 150 + 20 * m - 3 * q + 7 * m * m * q - 0.4 * m * q * q + 0.05 * q ** 3
    valid = np.ones(M.shape, bool)
    assert degree_for(MU0, Q, valid) == 3
    f, sigma = response_surface(MU0, Q, cubic(M, QQ), valid, 3)
    assert sigma < 1e-9 and f(0.81, 5.03) == pytest.approx(cubic(0.81, 5.03), rel=1e-12)
    # 3 × 3: a quadratic (6 terms, 3 to spare); 2 × 5: nothing
    assert degree_for(MU0[:3], Q[:3], np.ones((3, 3), bool)) == 2
    assert degree_for(MU0[:2], Q, np.ones((2, 5), bool)) is None


def test_batch_means_error_of_independent_blocks_is_the_textbook_one():
    from sphcut_cli.identify.steady import batch_means_error
    # five blocks of four equal-weight rows whose block means are 1, 2, 3, 4, 5: their standard
    # deviation √2.5 over √5, by hand 0.7071
    v = np.repeat([1.0, 2.0, 3.0, 4.0, 5.0], 4) + np.tile([-0.1, 0.1, -0.2, 0.2], 5)
    assert batch_means_error(v, np.ones_like(v)) == pytest.approx(np.sqrt(2.5 / 5), rel=1e-12)
    assert batch_means_error(v[:3], np.ones(3)) == 0.0
