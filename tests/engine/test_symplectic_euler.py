"""The symplectic Euler scheme (numerics.integrator = "symplectic_euler"): one step of the engine
equals the step composed by hand from the NumPy oracle's rates (tests/naive.py), vⁿ⁺¹ = vⁿ + dt
a(yⁿ), then xⁿ⁺¹, ρⁿ⁺¹, Sⁿ⁺¹ and Tⁿ⁺¹ from the rates at (xⁿ, vⁿ⁺¹, Sⁿ, Tⁿ); its second, kinematic
walk of the pairs in blocks, one pair at a time and gathered alike."""
import numpy as np
import pytest

from sphcut_cli.engine.cpu import CpuEngine
from sphcut_cli.physics.build import PhysicsOptions
from sphcut_cli.physics.layout import (
    FIXED_TEMPERATURE, FLAGS, RHO, SXX, SXY, SYY, SZZ, T, VX, VY, X, Y,
)
from tests import naive
from tests.engine.test_cpu_vs_naive import batch, to_naive

# the fields a step advances, and the oracle's rate of each
ADVANCED = {X: "dx", Y: "dy", RHO: "drho", SXX: "dsxx", SXY: "dsxy", SYY: "dsyy", SZZ: "dszz",
            T: "dT"}


def oracle_step(st, dt, correct):
    """The symplectic Euler step of st's particles (in id order) from the oracle's rates:
    {state column: its change over the step}."""
    p = {k: np.array(v) for k, v in to_naive(st).items()}
    num = dict(h=st.num[0]["h"], alpha=1.0, beta=1.0, eps=0.3, n=4.0,
               wdx=st.num[0]["kernel_at_dx"], xsph=0.5)
    first = naive.rates(p, num, correct=correct)
    kicked = dict(p, vx=p["vx"] + dt * first["dvx"], vy=p["vy"] + dt * first["dvy"])
    second = naive.rates(kicked, num, correct=correct)
    change = {col: dt * second[name] for col, name in ADVANCED.items()}
    change[VX], change[VY] = dt * first["dvx"], dt * first["dvy"]
    held = (st.iv[FLAGS] & FIXED_TEMPERATURE) != 0
    change[T] = np.where(held, 0.0, change[T])
    return change


# the pair sums one at a time and in blocks (a wide kernel: more pairs than a block), and the
# gather (the CUDA engine's summation) on the corrected gradient
@pytest.mark.parametrize("correct,blocks,gather,h_over_dx", [
    (False, False, False, 1.5), (True, False, True, 1.5), (False, True, False, 3.0)])
def test_a_step_is_the_kick_then_the_rest_from_the_new_velocity(correct, blocks, gather,
                                                                  h_over_dx):
    options = PhysicsOptions(plasticity=False, gradient_correction=correct,
                             integrator="symplectic_euler")
    st = batch(6, h_over_dx)
    dt = 2e-5   # a particle moves up to some 0.06 dx, its stress changes by a few per cent
    expected = oracle_step(st, dt, correct)
    before = st.s.copy()
    eng = CpuEngine(options, gather=gather, blocks=blocks)
    eng.prepare(st)
    eng.step(st, dt)
    order = st.by_id()
    for col, want in expected.items():
        got = st.s[col, order] - before[col]
        scale = np.abs(want).max()
        assert scale > 0, col
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-11 * scale, err_msg=str(col))


def test_the_kinematic_walk_in_blocks_is_the_one_pair_at_a_time_bit_for_bit():
    options = PhysicsOptions(integrator="symplectic_euler")
    states = []
    for blocks in (False, True):
        st = batch(4, 3.0)
        eng = CpuEngine(options, blocks=blocks)
        eng.prepare(st)
        for _ in range(3):
            eng.step(st, 2e-5)
        states.append(st.s[:, st.by_id()])
    np.testing.assert_array_equal(states[0], states[1])
