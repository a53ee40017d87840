"""Richardson extrapolation (Celik et al. 2008) against sequences whose limit is known."""
import math

import pytest

from sphcut_cli.bench.convergence import first_within_5_percent, richardson

ROWS = [17, 21, 29, 41]                      # the cut's refinement: uneven ratios
DX = [0.3e-3 / (r - 1) for r in ROWS]        # 0.3 mm of workpiece over that many rows


@pytest.mark.parametrize("p", [0.7, 1.0, 2.0])
def test_power_law_sequence_gives_its_order_and_limit(p):
    f = [64.0 + 1.5e5 * h ** p if p < 1.5 else 64.0 + 4e8 * h ** p for h in DX]
    c = richardson(DX, f)
    assert c.asymptotic
    assert c.order == pytest.approx(p, rel=1e-8)
    assert c.extrapolated == pytest.approx(64.0, rel=1e-10)


def test_uncertainty_is_the_papers_gci():
    # f = 1 + h², h1 = 0.1, r = 2: p = 2 and GCI·|f1| = 1.25 |f1 − f2|/(r^p − 1), by hand
    h = [0.1, 0.2, 0.4]
    c = richardson(h, [1 + x * x for x in h])
    assert c.uncertainty == pytest.approx(1.25 * (0.04 - 0.01) / 3, rel=1e-12)


def test_oscillating_values_claim_no_order():
    c = richardson(DX[:3], [100.0, 104.0, 99.0])      # 17, 21, 29 rows
    assert not c.asymptotic and math.isnan(c.order)
    assert c.extrapolated == 99.0 and c.uncertainty == 5.0   # the finest, and the spread


def test_coarsest_spacing_within_5_percent_of_the_limit():
    f = [100.0 + 4e5 * h for h in DX]         # p = 1, limit 100
    c = richardson(DX, f)
    # by hand: 4e5 h ≤ 5 ⇔ h ≤ 12.5 µm ⇔ rows ≥ 25: 29 and 41 rows are within, 21 is not
    assert first_within_5_percent(DX, f, c) == pytest.approx(DX[2])


def test_differences_that_grow_under_refinement_claim_no_order():
    # 17, 21, 29 rows: 178.0, 175.1, 164.3 N/mm. For f = f∞ + C h^p, p > 0, the ratio of the
    # differences (f21 − f17)/(f29 − f21) is at least ln(20/16)/ln(28/20) = 0.66; here 0.27
    c = richardson(DX[:3], [178.0, 175.1, 164.3])
    assert not c.asymptotic and math.isnan(c.order)
    assert c.extrapolated == 164.3 and c.uncertainty == pytest.approx(13.7)
