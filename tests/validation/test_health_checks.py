"""Each health check, provoked the way SPH solid runs are known to fail, reports its own reason
(check, time, step, particles) and the run keeps its last good state. Spacing collapse
(tensile instability) and tool penetration are provoked in test_gray_2001_plate.py and
test_cutting.py."""
import numpy as np
import pytest

from tests.validation.helpers import run

PROVOKED = {
    # CFL 3: the explicit step is unstable; energy is checked every row and grows first
    "energy_growth": ("plate", ["numerics.cfl=3.0", "plate.end_time_s=0.05"]),
    # the same blow-up seen only at the end (one row): by then the state is NaN
    "non_finite": ("plate", ["numerics.cfl=3.0", "plate.end_time_s=0.05",
                             "output.history_rows=1"]),
    # rings at 2000 m/s (half the sound speed): the impact crushes the contact zone
    "density": ("rings", ["rings.speed_m_per_s=2000", "rings.spacing_m=1e-3"]),
    # rings at 1000 m/s, pairing not fatal: the splash throws particles out of the domain box
    # (without the energy books, whose 5 % margin stops this splash at step 332, and without
    # the separation check, which stops it first, at step 111)
    "left_domain": ("rings", ["rings.speed_m_per_s=1000", "rings.spacing_m=1e-3",
                              "rings.end_time_s=6e-4", "numerics.stop_on_pairing=false",
                              "numerics.energy_books=false", "numerics.max_unborne_strain=100"]),
    # the classic plate without artificial stress at V_f = 0.05, held by the image clamp: its
    # particles part at the clamp face into strands that stay linked within 1.5 dx, none
    # collapses (and without the energy books it ran to its end as "complete")
    "separation": ("plate", ["numerics.gradient_correction=false",
                             "numerics.artificial_stress.epsilon=0.0",
                             "plate.tip_speed_fraction=0.05", "plate.end_time_s=0.05",
                             "numerics.energy_books=false"]),
    # one Newton iteration for the Johnson–Cook return: it cannot converge at first yield
    "return_mapping": ("../ti6al4v-quick", ["numerics.return_max_iterations=1",
                                            "workpiece.length_mm=0.7", "cut.length_mm=0.05"]),
}


@pytest.mark.parametrize("check", PROVOKED)
def test_provoked_failure_is_reported_by_its_own_check(tmp_path, check):
    scene, overrides = PROVOKED[check]
    _, res, history, snaps = run(tmp_path, scene, *overrides)
    assert res.status == "failed"
    assert res.failure_reason.startswith(check + ":"), res.failure_reason
    assert " at t = " in res.failure_reason and "(step " in res.failure_reason
    if check != "energy_growth":                 # a whole-case check names no particle
        assert "#" in res.failure_reason         # particle ids and positions
    t_fail = snaps[-1][0]
    assert f"t = {t_fail:.6g} s" in res.failure_reason
    if len(history["time"]) > 1:                 # the row before the failure is kept, whole
        t_good, good = snaps[-2]
        assert t_good < t_fail and t_good == history["time"][-2]
        assert all(np.isfinite(v).all() for v in good.values())
    if check == "non_finite":   # the failed state's plot frames what is still finite
        from sphcut_cli.plots import field_plot
        assert not np.isfinite(snaps[-1][1]["x"]).all()
        png = field_plot(res.path, tmp_path / "fields.png")
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_books_that_stop_closing_stop_the_run(tmp_path):
    # the same splash with the books on: the booked energy (kinetic, elastic, viscous, less the
    # artificial stress's work) outgrows what the rings were given by more than 5 % (the
    # separation check, which stops the splash first, left out)
    _, res, h, _ = run(tmp_path, "rings", "rings.speed_m_per_s=1000", "rings.spacing_m=1e-3",
                       "rings.end_time_s=6e-4", "numerics.stop_on_pairing=false",
                       "numerics.max_unborne_strain=100")
    assert res.status == "failed"
    assert res.failure_reason.startswith("energy_growth: booked energy")
    assert "more than 5 %" in res.failure_reason
    # the balance row by row: within the margin up to the row before the failure
    balance, e0 = np.asarray(h["energy_balance"]), h["kinetic_energy"][0]
    assert np.abs(balance[:-1]).max() < 0.05 * e0 * 1.05
