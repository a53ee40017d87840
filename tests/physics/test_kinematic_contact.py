"""The kinematic contact by hand (docs/method.md §3): a particle driven onto each face of the
rigid tool (the rake, the edge arc, the flank) ends on the surface with its approach stopped by the
impulse m v_n; friction sticks (the tangential impulse −m v_t) below μ times the normal impulse and
slides at it above; the friction's heat is the tangential impulse's work against the slip; a
particle loaded onto a face and pulled along it feels μN while it slides and the pull while it
sticks, and the heat is the sliding work μN × distance."""
import math

import numpy as np
import pytest

from sphcut_cli.physics.build import PhysicsOptions, make_physics
from sphcut_cli.physics.contact_laws import tool_record
from sphcut_cli.physics.layout import (
    CASE, DEPTH, FTX, FTY, IMPX, IMPY, M, MAT, N_CONTACT, N_INT,
    N_STATE, QTOOL, T, VX, VY, WCON, WFR, X, Y,
)
from sphcut_cli.physics.records import LAW_COULOMB, friction_laws
from sphcut_cli.scenes.common import material_row

ph = make_physics(PhysicsOptions(contact=True, contact_method="kinematic", conduction=False,
                                 plasticity=False))
R, DX, DT = 20e-6, 5e-6, 2e-9
MASS = 4430.0 * DX * DX
CP = 553.0
SPEED = 5.0                                  # the tool's, along +x


def tool(rake=10.0, heat_to_tool=0.0):
    return tool_record(rake, 7.0, R, tip_x0=0.0, tip_y0=0.0, speed=SPEED,
                       heat_fraction=1.0, heat_to_tool_fraction=heat_to_tool)


def faces(tl):
    """(name, surface point, outward normal, tangent) of the rake, the edge arc and the flank,
    in the tool frame."""
    g = tl[0]
    c = np.array([g["arc_x"], g["arc_y"]])
    nr, nf = np.array([g["rake_nx"], g["rake_ny"]]), np.array([g["flank_nx"], g["flank_ny"]])
    mid = (nr + nf) / np.linalg.norm(nr + nf)
    out = []
    for name, n, along in (("rake", nr, [g["rake_tx"], g["rake_ty"]]), ("edge", mid, None),
                           ("flank", nf, [g["flank_tx"], g["flank_ty"]])):
        base = c + R * n + (40e-6 * np.array(along) if along is not None else 0.0)
        tan = np.array(along) if along is not None else np.array([-n[1], n[0]])
        out.append((name, base, n, tan))
    return out


def particle(position, velocity, mu):
    """The arrays of one free workpiece particle at position (lab frame, t = 0) [m] with
    velocity [m/s], Coulomb friction μ."""
    s, s0 = np.zeros((N_STATE, 1)), np.zeros((N_STATE, 1))
    s[X, 0], s[Y, 0] = position
    s[VX, 0], s[VY, 0] = velocity
    s[M, 0], s[T, 0] = MASS, 300.0
    iv = np.zeros((N_INT, 1), dtype=np.int64)
    iv[CASE, 0] = iv[MAT, 0] = 0
    mat = np.array([material_row(4430.0, 110e9, 0.35, specific_heat=CP)])
    return dict(s=s, s0=s0, cont=np.zeros((N_CONTACT, 1)), iv=iv,
                mat=mat, friction=friction_laws(1, mu=mu, law=LAW_COULOMB))


def contact(p, tl, t):
    ph.contact_i(0, p["s"], p["s0"], p["cont"], p["iv"], p["mat"], tl, p["friction"],
                 t, DT)


def gap_of(p, tl, t):
    g = tl[0]
    return ph.tool_gap(p["s"][X, 0] - (g["tip_x0"] + g["speed"] * t), p["s"][Y, 0] - g["tip_y0"],
                       g)[0]


@pytest.mark.parametrize("face", ["rake", "edge", "flank"])
@pytest.mark.parametrize("vt, mu, sticks", [(0.3, 0.5, True), (3.0, 0.2, False)])
def test_a_particle_driven_onto_each_face_is_stopped_by_the_impulse_m_vn(face, vt, mu, sticks):
    tl = tool()
    name, base, n, tan = next(f for f in faces(tl) if f[0] == face)
    t, vn = 3e-7, 2.0                                 # approaching at 2 m/s relative to the tool
    depth = 0.2 * DX
    p = particle(base - depth * n + np.array([SPEED * t, 0.0]),
                 np.array([SPEED, 0.0]) - vn * n + vt * tan, mu)
    contact(p, tl, t)
    s, cont = p["s"], p["cont"]
    assert abs(gap_of(p, tl, t)) < 1e-9 * DX              # on the surface (round-off)
    assert cont[DEPTH, 0] == pytest.approx(depth, rel=1e-9)
    j = np.array([cont[IMPX, 0], cont[IMPY, 0]])
    assert j @ n == pytest.approx(MASS * vn, rel=1e-12)
    rel = np.array([s[VX, 0] - SPEED, s[VY, 0]])
    assert rel @ n == pytest.approx(0.0, abs=1e-12 * vn)
    jt = j @ tan
    if sticks:                                        # m v_t = 0.3 m ≤ μ m v_n = 1.0 m
        assert jt == pytest.approx(-MASS * vt, rel=1e-12)
        assert rel @ tan == pytest.approx(0.0, abs=1e-12 * vt)
        heat = 0.5 * MASS * vt ** 2
    else:                                             # 3 m > 0.4 m: it slides, |j_t| = μ j_n
        assert jt == pytest.approx(-mu * MASS * vn, rel=1e-12)
        assert rel @ tan == pytest.approx(vt - mu * vn, rel=1e-12)
        heat = mu * MASS * vn * (vt - 0.5 * mu * vn)  # |j_t| × the mean of the slip
    assert cont[WFR, 0] == pytest.approx(heat, rel=1e-12)
    assert s[T, 0] - 300.0 == pytest.approx(heat / (MASS * CP), rel=1e-9)
    # what the tool's motion lost: the particle's relative kinetic energy that the impulse took
    assert cont[WCON, 0] == pytest.approx(
        0.5 * MASS * (vn ** 2 + vt ** 2 - (rel @ rel)), rel=1e-12)


def test_a_particle_leaving_the_tool_is_put_on_its_surface_and_let_go():
    tl = tool()
    name, base, n, tan = faces(tl)[0]
    p = particle(base - 0.1 * DX * n, np.array([SPEED, 0.0]) + 1.0 * n + 2.0 * tan, 0.5)
    contact(p, tl, 0.0)
    assert abs(gap_of(p, tl, 0.0)) < 1e-9 * DX
    assert p["cont"][IMPX, 0] == p["cont"][IMPY, 0] == 0.0      # no impulse pulls it back
    leaving = np.array([SPEED, 0.0]) + n + 2 * tan
    assert (p["s"][VX, 0], p["s"][VY, 0]) == pytest.approx(tuple(leaving))
    assert p["cont"][WFR, 0] == 0.0


def test_a_particle_outside_the_tool_feels_nothing():
    tl = tool()
    name, base, n, tan = faces(tl)[2]
    p = particle(base + 0.01 * DX * n, np.array([SPEED, 0.0]) - 3.0 * n, 0.5)
    contact(p, tl, 0.0)
    assert p["cont"][IMPX, 0] == p["cont"][IMPY, 0] == p["cont"][WCON, 0] == 0.0
    assert p["s"][VX, 0] == pytest.approx(SPEED - 3.0 * n[0])


@pytest.mark.parametrize("face", ["rake", "flank"])
@pytest.mark.parametrize("pull_over_load", [0.3, 0.7])
def test_a_loaded_particle_pulled_along_a_face_feels_mu_n_or_sticks(face, pull_over_load):
    # a normal load N onto the face and a pull P along it, applied by hand each step (x, v by
    # symplectic Euler), the contact after: it slides against μN when P > μN (μ = 0.5), sticks
    # when P < μN; the heat is the sliding work μN × the distance slid
    mu, load, steps = 0.5, 200.0, 100                # N/m of depth; slides ≤ 7 µm
    pull = pull_over_load * load
    tl = tool(heat_to_tool=0.25)
    name, base, n, tan = next(f for f in faces(tl) if f[0] == face)
    p = particle(base, np.array([SPEED, 0.0]), mu)
    s = p["s"]
    force = -load * n + pull * tan
    start = base.copy()
    for k in range(1, steps + 1):
        s[VX, 0] += force[0] / MASS * DT
        s[VY, 0] += force[1] / MASS * DT
        s[X, 0] += s[VX, 0] * DT
        s[Y, 0] += s[VY, 0] * DT
        contact(p, tl, k * DT)
        assert gap_of(p, tl, k * DT) > -1e-3 * DX            # never inside by 10⁻³ dx
    j = np.array([p["cont"][IMPX, 0], p["cont"][IMPY, 0]])
    time = steps * DT
    assert j @ n / time == pytest.approx(load, rel=1e-9)     # the face carries the load
    slid = (np.array([s[X, 0], s[Y, 0]]) - start - np.array([SPEED * time, 0.0])) @ tan
    creep = steps * pull * DT * DT / MASS   # each step's pull moves it before the contact acts
    if pull_over_load > mu:
        assert -(j @ tan) / time == pytest.approx(mu * load, rel=1e-9)
        # the slip grows by a dt a step, a = (P − μN)/m; the heat is μN dt a step times the
        # mean of the slip before and after its impulse: μN × the distance slid as dt → 0
        a = (pull - mu * load) / MASS
        assert slid == pytest.approx(a * DT * DT * steps * (steps - 1) / 2 + creep, rel=1e-9)
        work = mu * load * DT * DT * (a * steps * (steps - 1) / 2
                                      + steps * (pull - 0.5 * mu * load) / MASS)
        assert p["cont"][WFR, 0] == pytest.approx(work, rel=1e-9)
        # which is μN × (the distance slid less half a step's friction deceleration a step)
        assert work == pytest.approx(
            mu * load * (slid - steps * 0.5 * mu * load * DT * DT / MASS), rel=1e-9)
    else:
        assert -(j @ tan) / time == pytest.approx(pull, rel=1e-9)
        assert slid == pytest.approx(creep, rel=1e-9)             # O(dt): no sliding
        # a step's pull stopped: ½ m (P dt/m)² a step, which vanishes as dt does
        assert p["cont"][WFR, 0] == pytest.approx(steps * 0.5 * (pull * DT) ** 2 / MASS,
                                                  rel=1e-9)
    assert p["cont"][QTOOL, 0] == pytest.approx(0.25 * p["cont"][WFR, 0], rel=1e-12)
    assert s[T, 0] - 300.0 == pytest.approx(0.75 * p["cont"][WFR, 0] / (MASS * CP), rel=1e-9)


def test_friction_forces_are_the_step_impulses_over_dt():
    tl = tool()
    name, base, n, tan = faces(tl)[0]
    p = particle(base - 0.05 * DX * n, np.array([SPEED, 0.0]) - 1.0 * n + 4.0 * tan, 0.3)
    contact(p, tl, 0.0)
    ft = np.array([p["cont"][FTX, 0], p["cont"][FTY, 0]])
    assert ft * DT == pytest.approx(-0.3 * MASS * 1.0 * tan, rel=1e-12)
    assert math.hypot(*ft) * DT == pytest.approx(0.3 * MASS, rel=1e-12)


kicked = make_physics(PhysicsOptions(contact=True, contact_method="kinematic", conduction=False,
                                     plasticity=False, integrator="symplectic_euler"))


@pytest.mark.parametrize("face", ["rake", "edge", "flank"])
@pytest.mark.parametrize("vt, mu, sticks", [(0.3, 0.5, True), (3.0, 0.2, False)])
def test_the_kicked_velocity_is_stopped_at_the_surface(face, vt, mu, sticks):
    # the symplectic Euler scheme's contact (contact_kick_i): a particle d outside the face whose
    # kicked velocity would take it v_n dt − d inside by the step's end lands on the surface
    tl = tool()
    name, base, n, tan = next(f for f in faces(tl) if f[0] == face)
    t, vn = 3e-7, 2.0
    d = 0.5 * vn * DT                       # outside by half a step's approach
    # at the step's start (the tool then at t − dt): d outside; the tool at t is the step's end
    p = particle(base + d * n + np.array([SPEED * (t - DT), 0.0]),
                 np.array([SPEED, 0.0]) - vn * n + vt * tan, mu)
    v0 = np.array([p["s"][VX, 0] - SPEED, p["s"][VY, 0]])
    kicked.contact_kick_i(0, p["s"], p["s0"], p["cont"], p["iv"], p["mat"], tl, p["friction"],
                          t, DT)
    s, cont = p["s"], p["cont"]
    # by hand: where the kicked velocity would take it (tool frame), the gap and normal there
    g = tl[0]
    end = base + d * n + DT * v0
    if face == "edge":
        q = end - np.array([g["arc_x"], g["arc_y"]])
        n_end, gap = q / np.linalg.norm(q), np.linalg.norm(q) - R
    else:
        n_end, gap = n, (end - base) @ n
    assert gap == pytest.approx(d - vn * DT, rel=1e-3)           # inside by v_n dt − d
    rel = np.array([s[VX, 0] - SPEED, s[VY, 0]])
    assert rel @ n_end == pytest.approx(v0 @ n_end - gap / DT, rel=1e-9)   # ends on it
    j = np.array([cont[IMPX, 0], cont[IMPY, 0]])
    jn = -MASS * gap / DT
    t_end = np.array([-n_end[1], n_end[0]])
    vt_end = v0 @ t_end
    assert j @ n_end == pytest.approx(jn, rel=1e-9)
    if sticks:
        assert j @ t_end == pytest.approx(-MASS * vt_end, rel=1e-9)
        assert abs(cont[WFR, 0]) < 1e-12 * MASS * vt ** 2
    else:                                   # the slip left after μ j_n, which it works against
        assert abs(j @ t_end) == pytest.approx(mu * jn, rel=1e-9)
        assert cont[WFR, 0] == pytest.approx(mu * jn * (abs(vt_end) - mu * jn / MASS), rel=1e-9)
        # the heat goes to the temperature the corrector integrates from (the step's start)
        assert p["s0"][T, 0] == pytest.approx(cont[WFR, 0] / (MASS * CP), rel=1e-12)
        assert p["s0"][T, 0] > 0.0
    # its work at the velocity it leaves (the scheme's power at vⁿ⁺¹): −j·v_rel after
    assert cont[WCON, 0] == pytest.approx(-(j @ rel), rel=1e-9)
