"""The tool pressing blocks of particles, through the real CPU engine (contact after the corrector).

1. A rigid block (all particles fixed) and a 10° rake face moving into it at v: with the penalty
   and the tangential spring both α_c m/dt², the hand calculation gives the force exactly — along
   the tool's motion while friction sticks (μ > tan 10°), f_N (cos γ + μ sin γ, sin γ − μ cos γ)
   per particle once it slides (μ < tan 10°).
2. A free elastic block thrown at the rake face bounces off: the impulse the tool gave equals the
   block's change of momentum (a conservation law; the SPH forces are pairwise antisymmetric),
   with either contact; the kinematic contact's impulse acts within its step, and no particle
   ends a step inside the tool.
"""
import math

import numpy as np
import pytest

from sphcut_cli.case.models import Numerics
from sphcut_cli.engine.cpu import CpuEngine
from sphcut_cli.physics.build import PhysicsOptions
from sphcut_cli.physics.contact_laws import tool_record
from sphcut_cli.physics.layout import (
    FIXED_VELOCITY, FNX, FNY, FTX, FTY, IMPX, IMPY, M, VX, VY, X,
)
from sphcut_cli.physics.records import LAW_COULOMB, friction_laws
from sphcut_cli.scenes.common import (
    Scene, material_row, numerics_record, square_lattice,
)
from sphcut_cli.scenes.time_step import mechanical_time_step

E, NU, RHO, DX = 100e9, 0.3, 5000.0, 10e-6
ALPHA_C = 0.1


def block(nx, ny, rake_deg, mu, fixed, speed, vx0=0.0, contact="penalty"):
    x, y = square_lattice(0.0, nx * DX, 0.0, ny * DX, DX)
    n = len(x)
    mat = np.array([material_row(RHO, E, NU)])
    numerics = Numerics()
    num = numerics_record(numerics, DX)
    dt = mechanical_time_step(numerics, num[0]["h"], mat, abs(vx0) + speed)
    # tip 5 dx below the block; the face just clear of the bottom particle of column 0
    tool = tool_record(rake_deg, 7.0, 0.0, tip_y0=-5 * DX,
                       tip_x0=0.49 * DX + 5.5 * DX * math.tan(math.radians(rake_deg)),
                       speed=speed, contact_stiffness=ALPHA_C)
    friction = friction_laws(1, mu=mu, law=LAW_COULOMB)
    flags = np.full(n, FIXED_VELOCITY if fixed else 0, dtype=np.int64)
    # the kinematic contact as cases run it, with the symplectic Euler scheme
    options = PhysicsOptions(conduction=False, plasticity=False, contact=True,
                             contact_method=contact,
                             integrator="symplectic_euler" if contact == "kinematic" else
                             "predictor_corrector")
    scene = Scene("block", x, y, np.full(n, vx0), np.zeros(n), np.full(n, RHO),
                  np.full(n, RHO * DX * DX), np.full(n, 300.0), np.zeros(n, dtype=np.int64), flags,
                  np.zeros(n, dtype=np.int64), mat, num, (-40 * DX, -40 * DX, 40 * DX, 40 * DX),
                  DX, dt, 0, options, tool=tool, friction=friction)
    state = scene.state()
    engine = CpuEngine(options)
    engine.prepare(state)
    return scene, state, engine


def advance(engine, state, dt, n_steps):
    for k in range(n_steps):
        engine.step(state, dt, k * dt)


def column_zero_gaps(scene, state, t):
    """Hand gaps of the block's first column against the rake face at time t (sharp tool)."""
    g = state.tool[0]
    nrx, nry = g["rake_nx"], g["rake_ny"]
    x = 0.5 * DX - (g["tip_x0"] + g["speed"] * t)
    y = (np.arange(8) + 0.5) * DX - g["tip_y0"]
    return x * nrx + y * nry          # the rake face passes through the tip (r = 0)


@pytest.mark.parametrize("mu, sticks", [(0.5, True), (0.1, False)])
def test_rigid_block_forces_match_the_hand_calculation(mu, sticks):
    rake, speed, n_steps = 10.0, 60.0, 30
    scene, state, engine = block(4, 8, rake, mu, fixed=True, speed=speed)
    advance(engine, state, scene.dt, n_steps)
    dt, m, g = scene.dt, RHO * DX * DX, math.radians(rake)
    gaps = column_zero_gaps(scene, state, n_steps * dt)
    assert (gaps < 0).sum() >= 2                             # the face leans back: 2 rows
    fn = ALPHA_C * m * np.maximum(-gaps, 0.0) / dt ** 2      # normal force per particle
    # the tangential spring grows by α_c m |v_t|/dt a step (v_t = v sin γ), capped at μ f_N:
    # it slides in the first steps of contact, while f_N is still small
    ft = np.zeros_like(fn)
    for j in range(1, n_steps + 1):
        fn_j = ALPHA_C * m * np.maximum(-column_zero_gaps(scene, state, j * dt), 0.0) / dt ** 2
        ft = np.where(fn_j > 0, np.minimum(ft + ALPHA_C * m * speed * math.sin(g) / dt,
                                           mu * fn_j), 0.0)
    assert (ft[fn > 0] < mu * fn[fn > 0]).all() == sticks
    # friction on the block opposes its slip up the face, t = (−sin γ, cos γ)
    fx_hand = (fn * math.cos(g) + ft * math.sin(g)).sum()
    fy_hand = (fn * math.sin(g) - ft * math.cos(g)).sum()
    fx = (state.cont[FNX] + state.cont[FTX]).sum()
    fy = (state.cont[FNY] + state.cont[FTY]).sum()
    assert fx == pytest.approx(fx_hand, rel=1e-9)
    assert fy == pytest.approx(fy_hand, rel=1e-9)
    if sticks:   # a spring of the whole tool displacement: nearly along the motion
        assert abs(fy) < 0.1 * fx


@pytest.mark.parametrize("contact", ["penalty", "kinematic"])
def test_free_block_bouncing_off_the_rake_face_conserves_momentum(contact):
    # the block flies at −20 m/s into a face moving at +1 m/s, and rebounds
    scene, state, engine = block(12, 8, 0.0, 0.2, fixed=False, speed=1.0, vx0=-20.0,
                                 contact=contact)
    state.tool[0]["tip_x0"] = -0.6 * DX   # a vertical face just left of the block
    mass = state.s[M].sum()
    p0 = (state.s[M] * state.s[VX]).sum()
    deepest = 0.0
    for k in range(4000):
        engine.step(state, scene.dt, k * scene.dt)
        if contact == "kinematic" and k % 50 == 0:   # the face is x = tip, the rake normal +x
            tip = state.tool[0]["tip_x0"] + state.tool[0]["speed"] * (k + 1) * scene.dt
            deepest = max(deepest, float((tip - state.s[X]).max()))
    p1x = (state.s[M] * state.s[VX]).sum()
    p1y = (state.s[M] * state.s[VY]).sum()
    # the penalty's last contact force is stored but not applied yet; the kinematic one acted
    pending_x = (state.cont[FNX] + state.cont[FTX]).sum() * scene.dt
    pending_y = (state.cont[FNY] + state.cont[FTY]).sum() * scene.dt
    if contact == "kinematic":
        pending_x = pending_y = 0.0
        assert deepest < 1e-3 * DX
    assert state.cont[IMPX].sum() > 0.5 * mass * 20.0          # it did hit
    assert p1x / mass > 1.0                                     # and bounced off the face
    assert p1x - p0 == pytest.approx(state.cont[IMPX].sum() - pending_x, rel=1e-9)
    assert p1y == pytest.approx(state.cont[IMPY].sum() - pending_y, abs=1e-9 * abs(p0))
