"""contact_i: the per-particle tool contact update, run after the corrector (docs/method.md §3).

At the new positions, with the tool moved to the new time: gap and normal against the analytic
tool, penalty force, elastic–plastic Coulomb friction with μ(T) or constant μ, frictional heat.
The forces act in the next step's momentum equation. Each particle writes only its own columns.
"""
import math

from numba import njit

from .layout import (
    CASE, DEPTH, FIXED_TEMPERATURE, FLAGS, FNX, FNY, FTX, FTY, IMPX, IMPY, M, MAT, MAT_CP,
    MAT_MECHANICAL, MAT_TM, MAT_TR, QHELD, QTOOL, RESTING, T, VX, VY, WCON, WFR, X, Y,
)
from .records import LAW_COULOMB


def make_contact_i(ph):
    F = ph.F
    zero, half = F(0.0), F(0.5)
    tool_gap, penalty_force = ph.tool_gap, ph.penalty_force
    friction_force, friction_coefficient = ph.friction_force, ph.friction_coefficient
    rests_ahead = ph.rests_ahead

    @njit(inline="always", cache=True)
    def contact_i(i, s, s0, cont, iv, mat, tool, friction, t, dt):
        """method.md §3: contact and friction force on particle i at time t, and frictional heat.

        s, cont, iv: particle arrays [field, particle]; s0: the state at the step's start; tool:
        the tool record (records.TOOL, one element); friction: each case's friction law
        (records.FRICTION); t, dt [s]. Forces [N/m], heat and work [J/m].
        """
        m_i = iv[MAT, i]
        if mat[m_i, MAT_MECHANICAL] < half:
            return
        tl = tool[0]
        speed = tl.speed
        if iv[FLAGS, i] & RESTING:
            # it moves from the step the tool's tip comes within moving_ahead of it, from rest
            if not rests_ahead(s[X, i], tl.tip_x0 + speed * t, tl.moving_ahead):
                iv[FLAGS, i] &= ~RESTING
            return
        # the work the force of the step just taken took from the tool's motion, at the mean
        # velocity over the step (what the kinetic energy's change sees)
        fx, fy = cont[FNX, i] + cont[FTX, i], cont[FNY, i] + cont[FTY, i]
        cont[WCON, i] -= (fx * (half * (s[VX, i] + s0[VX, i]) - speed)
                          + fy * half * (s[VY, i] + s0[VY, i])) * dt
        px = s[X, i] - (tl.tip_x0 + speed * t)
        py = s[Y, i] - tl.tip_y0
        gap, nx, ny = tool_gap(px, py, tl)
        if gap >= zero:
            cont[FNX, i] = cont[FNY, i] = cont[FTX, i] = cont[FTY, i] = cont[DEPTH, i] = zero
            return
        cont[DEPTH, i] = -gap
        mass = s[M, i]
        alpha_c = tl.contact_stiffness
        fnx, fny = penalty_force(gap, nx, ny, mass, dt, alpha_c)
        fn = math.sqrt(fnx * fnx + fny * fny)
        law = friction[iv[CASE, i]]
        if law.law == LAW_COULOMB:
            mu = law.mu
        else:
            mu = friction_coefficient(s[T, i], law.mu0, law.q, mat[m_i, MAT_TR],
                                      mat[m_i, MAT_TM])
        vx, vy = s[VX, i] - speed, s[VY, i]
        ftx, fty, _ = friction_force(cont[FTX, i], cont[FTY, i], vx, vy, nx, ny, fn, mu, mass,
                                     dt, alpha_c)
        cont[FNX, i], cont[FNY, i], cont[FTX, i], cont[FTY, i] = fnx, fny, ftx, fty
        cont[IMPX, i] += (fnx + ftx) * dt
        cont[IMPY, i] += (fny + fty) * dt
        vn = vx * nx + vy * ny
        vtx, vty = vx - vn * nx, vy - vn * ny
        work = math.sqrt(ftx * ftx + fty * fty) * math.sqrt(vtx * vtx + vty * vty) * dt
        cont[WFR, i] += work
        heat = tl.heat_fraction * work
        to_tool = tl.heat_to_tool_fraction * heat
        cont[QTOOL, i] += to_tool
        if iv[FLAGS, i] & FIXED_TEMPERATURE:
            s[QHELD, i] += heat - to_tool
        else:
            s[T, i] += (heat - to_tool) / (mass * mat[m_i, MAT_CP])

    return contact_i
