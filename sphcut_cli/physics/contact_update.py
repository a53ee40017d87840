"""contact_i: the per-particle tool contact update, run after the corrector, and contact_kick_i,
the kinematic contact on the kicked velocity (docs/method.md §3).

At the new positions, with the tool moved to the new time: gap and normal against the analytic
tool, then one of two contacts (a build's options.contact_method):

- penalty (the default): the paper solver's spring f_N = α_c m |g|/dt² with elastic–plastic
  Coulomb friction, whose forces act in the next step's momentum equation;
- kinematic (with the symplectic Euler scheme): contact_kick_i, after the kick, gives a particle
  that would end the step inside the rigid tool the impulse that lands it on the surface, and
  friction returns the tangential impulse onto μ(T) times the normal one; after the corrector,
  what is left inside is put back on the surface and its approach stopped. The impulse acts
  within the step, so the tool's force is exactly the momentum it gave.

Either way: frictional heat and the running sums of impulse and work. Each particle writes only
its own columns.
"""
import math

from numba import njit

from .layout import (
    CASE, DEPTH, FIXED_TEMPERATURE, FIXED_VELOCITY, FLAGS, FNX, FNY, FTX, FTY, IMPX,
    IMPY, M, MAT, MAT_CP, MAT_MECHANICAL, MAT_TM, MAT_TR, QHELD, QTOOL, RESTING, T, VX, VY, WCON,
    WFR, X, Y,
)
from .records import LAW_COULOMB


def make_contact_i(ph):
    F = ph.F
    zero, half, one = F(0.0), F(0.5), F(1.0)
    tool_gap, penalty_force = ph.tool_gap, ph.penalty_force
    friction_force, friction_coefficient = ph.friction_force, ph.friction_coefficient
    approach_stop, friction_impulse = ph.approach_stop, ph.friction_impulse
    tangential_slip, rests_ahead = ph.tangential_slip, ph.rests_ahead
    KINEMATIC = ph.options.contact_method == "kinematic"
    # the symplectic Euler scheme stops the approach on the kicked velocity, before the stress
    # and the positions are taken from it (contact_kick_i); after the corrector only what is left
    KICKED = KINEMATIC and ph.options.integrator == "symplectic_euler"
    # an impulse's work is booked at the mean of the velocities before and after it (one the
    # positions moved with), or, on the kicked velocity that no position moved with, at the one
    # after it (the symplectic Euler scheme books every force's power at vⁿ⁺¹)
    W = one if KICKED else half

    @njit(inline="always", cache=True)
    def coefficient(s, iv, mat, friction, i, m_i):
        """Eqs. (1)–(2): μ of particle i's case, constant or μ(T) at its temperature [-]."""
        law = friction[iv[CASE, i]]
        if law.law == LAW_COULOMB:
            return law.mu
        return friction_coefficient(s[T, i], law.mu0, law.q, mat[m_i, MAT_TR], mat[m_i, MAT_TM])

    @njit(inline="always", cache=True)
    def friction_heat(s, cont, iv, mat, tl, i, m_i, work, heated):
        """method.md §3: particle i's friction work [J/m] booked, its share η heating the
        particle, less the tool's share; heated: the state whose T takes it (s, or s0 before
        the corrector integrates T from it)."""
        cont[WFR, i] += work
        heat = tl.heat_fraction * work
        to_tool = tl.heat_to_tool_fraction * heat
        cont[QTOOL, i] += to_tool
        if iv[FLAGS, i] & FIXED_TEMPERATURE:
            s[QHELD, i] += heat - to_tool
        else:
            heated[T, i] += (heat - to_tool) / (s[M, i] * mat[m_i, MAT_CP])

    @njit(inline="always", cache=True)
    def stopping_impulse(s, cont, iv, mat, friction, tl, i, m_i, dvn, nx, ny, dt, heated):
        """method.md §3: the impulse j = m Δv on particle i that changes its normal velocity
        relative to the tool by dvn ≥ 0 [m/s] along the outward normal n, with the friction's
        return on its tangential part; the work it takes from the tool's motion and the
        friction's heat, the tangential impulse's work against the slip. dt [s]; impulses
        [N s/m], the step's forces j/dt added to the particle's [N/m], work [J/m]; heated as
        friction_heat's."""
        mass, speed = s[M, i], tl.speed
        vx, vy = s[VX, i] - speed, s[VY, i]            # relative to the tool
        vtx, vty = tangential_slip(vx, vy, nx, ny)
        mu = coefficient(s, iv, mat, friction, i, m_i)
        jtx, jty = friction_impulse(vtx, vty, mass * dvn, mu, mass)
        jx, jy = mass * dvn * nx + jtx, mass * dvn * ny + jty
        wx, wy = vx + W * jx / mass, vy + W * jy / mass   # the velocity its work is at
        cont[WCON, i] -= jx * wx + jy * wy
        cont[FNX, i] += mass * dvn * nx / dt
        cont[FNY, i] += mass * dvn * ny / dt
        cont[FTX, i] += jtx / dt
        cont[FTY, i] += jty / dt
        cont[IMPX, i] += jx
        cont[IMPY, i] += jy
        s[VX, i] += jx / mass
        s[VY, i] += jy / mass
        ux, uy = vtx + W * jtx / mass, vty + W * jty / mass   # the slip it works against
        friction_heat(s, cont, iv, mat, tl, i, m_i, -(jtx * ux + jty * uy), heated)

    @njit(inline="always", cache=True)
    def kinematic_contact(s, cont, iv, mat, friction, tl, i, m_i, gap, nx, ny, dt):
        """method.md §3: particle i, a depth −gap inside the tool, back on its surface and its
        approach stopped, Δv_n = max(−v_n, 0), by stopping_impulse. gap [m] (< 0), n the
        outward normal, dt [s]."""
        if iv[FLAGS, i] & FIXED_VELOCITY:   # held by its own boundary
            return
        s[X, i] -= gap * nx
        s[Y, i] -= gap * ny
        vn = (s[VX, i] - tl.speed) * nx + s[VY, i] * ny
        stopping_impulse(s, cont, iv, mat, friction, tl, i, m_i, approach_stop(vn), nx, ny, dt,
                         s)

    @njit(inline="always", cache=True)
    def contact_kick_i(i, s, s0, cont, iv, mat, tool, friction, t, dt):
        """method.md §3, §6: the symplectic Euler scheme's contact on the kicked velocity: where
        particle i would end the step inside the tool (at xⁿ + dt vⁿ⁺¹, the tool at t), the
        impulse that takes it to the surface instead, Δv_n = −g/dt, with its friction; the
        stress and the positions are then taken from the velocity it leaves.

        s: state at xⁿ with the kicked velocity, cont, iv: particle arrays [field, particle];
        tool, friction: records; t the step's end, dt [s].
        """
        m_i = iv[MAT, i]
        cont[FNX, i] = cont[FNY, i] = cont[FTX, i] = cont[FTY, i] = zero
        if mat[m_i, MAT_MECHANICAL] < half or iv[FLAGS, i] & (RESTING | FIXED_VELOCITY):
            return
        tl = tool[0]
        px = s[X, i] + dt * s[VX, i] - (tl.tip_x0 + tl.speed * t)
        py = s[Y, i] + dt * s[VY, i] - tl.tip_y0
        gap, nx, ny = tool_gap(px, py, tl)
        if gap < zero:
            # its heat to the T the corrector integrates from
            stopping_impulse(s, cont, iv, mat, friction, tl, i, m_i, -gap / dt, nx, ny, dt, s0)

    @njit(inline="always", cache=True)
    def penalty_contact(s, cont, iv, mat, friction, tl, i, m_i, gap, nx, ny, dt):
        """method.md §3: the penalty force on particle i, a depth −gap inside the tool, and the
        elastic–plastic Coulomb friction with its history; they act in the next step. gap [m]
        (< 0), n the outward normal, dt [s]; forces [N/m], work [J/m]."""
        mass, speed = s[M, i], tl.speed
        alpha_c = tl.contact_stiffness
        fnx, fny = penalty_force(gap, nx, ny, mass, dt, alpha_c)
        fn = math.sqrt(fnx * fnx + fny * fny)
        mu = coefficient(s, iv, mat, friction, i, m_i)
        vx, vy = s[VX, i] - speed, s[VY, i]
        ftx, fty, _ = friction_force(cont[FTX, i], cont[FTY, i], vx, vy, nx, ny, fn, mu, mass,
                                     dt, alpha_c)
        cont[FNX, i], cont[FNY, i], cont[FTX, i], cont[FTY, i] = fnx, fny, ftx, fty
        cont[IMPX, i] += (fnx + ftx) * dt
        cont[IMPY, i] += (fny + fty) * dt
        vtx, vty = tangential_slip(vx, vy, nx, ny)
        work = math.sqrt(ftx * ftx + fty * fty) * math.sqrt(vtx * vtx + vty * vty) * dt
        friction_heat(s, cont, iv, mat, tl, i, m_i, work, s)

    @njit(inline="always", cache=True)
    def contact_i(i, s, s0, cont, iv, mat, tool, friction, t, dt):
        """method.md §3: contact and friction on particle i at time t, and frictional heat.

        s, cont, iv: particle arrays [field, particle]; s0: the state at the step's start;
        tool: the tool record (records.TOOL, one element); friction: each case's friction law
        (records.FRICTION); t, dt [s]. Forces [N/m], impulses [N s/m], heat and work [J/m].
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
        if not KINEMATIC:
            # the work the force of the step just taken took from the tool's motion, at the
            # mean velocity over the step (what the kinetic energy's change sees)
            fx, fy = cont[FNX, i] + cont[FTX, i], cont[FNY, i] + cont[FTY, i]
            cont[WCON, i] -= (fx * (half * (s[VX, i] + s0[VX, i]) - speed)
                              + fy * half * (s[VY, i] + s0[VY, i])) * dt
        px = s[X, i] - (tl.tip_x0 + speed * t)
        py = s[Y, i] - tl.tip_y0
        gap, nx, ny = tool_gap(px, py, tl)
        # the step's forces: the penalty keeps its friction's history where it touches; with
        # contact_kick_i they are its own, and this adds what is left
        if not KICKED and (gap >= zero or KINEMATIC):
            cont[FNX, i] = cont[FNY, i] = cont[FTX, i] = cont[FTY, i] = zero
        if gap >= zero:
            cont[DEPTH, i] = zero
            return
        cont[DEPTH, i] = -gap
        if KINEMATIC:
            kinematic_contact(s, cont, iv, mat, friction, tl, i, m_i, gap, nx, ny, dt)
        else:
            penalty_contact(s, cont, iv, mat, friction, tl, i, m_i, gap, nx, ny, dt)

    return contact_i, contact_kick_i
