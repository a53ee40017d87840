"""The early-stop test (identify.steady.steady_enough) on force histories made by hand: a flat
signal stops, a drifting one does not, nor one whose blocks scatter, nor a window too short."""
import numpy as np
import pytest

from sphcut_cli.identify.steady import steady_enough

T = 1.0e-4                 # simulated time [s]
SPEED = 5.0                # [m/s]: T × SPEED = 0.5 mm of cut, the window 0.7 × that = 0.35 mm
TIME = (np.arange(100) + 1) * T / 100
WINDOW = TIME > 0.3 * T    # the detected window (contact from the first row): 70 rows


def history(Fc, Ft):
    return {"time": list(TIME), "Fc": list(Fc), "Ft": list(Ft)}


FLAT = np.where(np.arange(100) % 2 == 0, 101.0, 99.0)   # ±1 % row to row


def test_a_flat_signal_with_row_to_row_noise_stops():
    assert steady_enough(history(FLAT, 0.6 * FLAT), SPEED, 0.3, 0.03)


def test_a_window_shorter_than_asked_does_not_stop():
    # 0.35 mm of window against 0.4 mm asked
    assert not steady_enough(history(FLAT, 0.6 * FLAT), SPEED, 0.4, 0.03)


def test_a_drift_of_6_percent_between_the_halves_does_not_stop():
    # Fc = 100 + 20 t/T: the halves' means 109.5 and 116.5 (by hand), 6.2 % of 113 apart
    ramp = 100.0 + 20.0 * TIME / T
    assert not steady_enough(history(ramp, FLAT), SPEED, 0.3, 0.03)
    assert steady_enough(history(ramp, FLAT), SPEED, 0.3, 0.07)
    # and Ft is held to the same test as Fc
    assert not steady_enough(history(FLAT, 0.6 * ramp), SPEED, 0.3, 0.03)


def test_halves_that_agree_but_blocks_that_scatter_do_not_stop():
    # five blocks of 14 rows at 118, 88, 118, 88, 118: both halves average 106, the block
    # means' standard error is 16.43/√5 = 7.35 (6.9 % of 106)
    v = np.full(100, 100.0)
    blocks = np.repeat([118.0, 88.0, 118.0, 88.0, 118.0], 14)
    v[WINDOW] = blocks
    rows = np.nonzero(WINDOW)[0]
    assert v[rows[:35]].mean() == pytest.approx(v[rows[35:]].mean())
    assert v[rows].mean() == pytest.approx(106.0)
    assert not steady_enough(history(v, FLAT), SPEED, 0.3, 0.065)
    assert steady_enough(history(v, FLAT), SPEED, 0.3, 0.075)
