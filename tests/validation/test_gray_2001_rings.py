"""Colliding rubber rings (Gray, Monaghan & Swift 2001), at dx = 1 mm for CI."""
import numpy as np
import pytest
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from tests.validation.helpers import run

DX = 1.0e-3


def components(x, y, radius):
    tree = cKDTree(np.c_[x, y])
    return connected_components(tree.sparse_distance_matrix(tree, radius).tocsr() > 0)[0]


def test_rings_bounce_apart_as_one_body_each(tmp_path):
    _, res, h, snaps = run(tmp_path, "rings", f"rings.spacing_m={DX}")
    assert res.status == "complete", res.failure_reason
    # centre-of-mass velocities reversed after contact (and equal and opposite: momentum)
    assert h["com_vx_left"][0] > 200 and h["com_vx_left"][-1] < -100
    assert h["com_vx_right"][-1] == pytest.approx(-h["com_vx_left"][-1], rel=1e-9)
    # total mechanical energy never grows (artificial viscosity only removes energy)
    e = h["kinetic_energy"] + h["internal_energy"]
    assert e.max() <= e[0] * (1 + 1e-3)
    _, last = snaps[-1]
    for body in (0, 1):
        on = last["body"] == body
        assert components(last["x"][on], last["y"][on], 1.5 * DX) == 1


def test_rings_without_artificial_stress_fracture_is_detected(tmp_path):
    _, res, _, _ = run(tmp_path, "rings", f"rings.spacing_m={DX}",
                       "numerics.artificial_stress.epsilon=0.0")
    # the rings part before their particles pair: the separation check stops them first
    assert res.status == "failed" and res.failure_reason.startswith("separation"), \
        res.failure_reason
