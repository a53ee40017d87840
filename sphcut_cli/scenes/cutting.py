"""Orthogonal cutting (method.md §3): a Ti6Al4V workpiece, a rigid analytic tool moving along +x,
optionally thermal tool particles; a batch of cases, one per (μ0, q) point.

Workpiece: a node lattice on [0, l_x] × [0, l_y], `particles_over_height` rows. The bottom row and
the far-end column are fixed and held at Tr, and so is the lower half of the entry face (x = 0),
below two spacings under the tool's path (entry_clamp).
"""
import math

import numpy as np

from ..physics.build import PhysicsOptions
from ..physics.contact_laws import lowest_point_offset, tool_record
from ..physics.layout import (
    FIXED_TEMPERATURE, FIXED_VELOCITY, IMPX, IMPY, MAT_RHO0, QTOOL, WCON, WFR, FNX, FNY, FTX,
    FTY, RESTING, T, X, Y,
)
from ..physics.layout import TOOL as RIGID_TOOL   # the flag (TOOL below is the material)
from ..physics.records import LAW_COULOMB, LAW_TEMPERATURE, friction_laws
from ..engine.health import HealthLimits
from ..engine.separation import pieces
from .common import (
    artificial_stress_options, Scene, material_row, numerics_record,
)
from .time_step import mechanical_time_step, thermal_time_step

WORKPIECE, TOOL = 0, 1        # material and body indices


def front_x(tool, y):
    """x of the tool's foremost surface point at heights y (tool frame, tip at the origin) [m];
    tool: the tool record (physics.records.TOOL, one element)."""
    tl = tool[0]
    nrx, nry, trx, tr_y = tl["rake_nx"], tl["rake_ny"], tl["rake_tx"], tl["rake_ty"]
    cx, cy, r = tl["arc_x"], tl["arc_y"], tl["edge_radius"]
    y = np.asarray(y, dtype=float)
    on_rake = cx + (r - (y - cy) * nry) / nrx
    above = (on_rake - cx) * trx + (y - cy) * tr_y >= 0.0
    on_arc = cx + np.sqrt(np.maximum(r * r - (y - cy) ** 2, 0.0))
    return np.where(above, on_rake, on_arc)


def tool_particles(tool, gap_fn, y_low, dx, size):
    """Lattice points at least dx/2 inside the tool, within `size` back and up of its front and
    lowest point (tool frame); returns x, y and the far-face mask (back face and top face)."""
    top = y_low + size
    ys = np.arange(y_low + 0.5 * dx, top, dx)
    x_front = float(front_x(tool, ys).max())
    xs = x_front - (np.arange(int(math.ceil(size / dx))) + 0.5) * dx
    X, Y = np.meshgrid(xs, ys)
    X, Y = X.ravel(), Y.ravel()
    inside = np.array([gap_fn(px, py, tool[0])[0] <= -0.5 * dx for px, py in zip(X, Y)])
    X, Y = X[inside], Y[inside]
    far = (X < xs.min() + 0.5 * dx) | (Y > ys.max() - 0.5 * dx)
    return X, Y, far


def entry_clamp(height, depth, dx):
    """The height up to which the entry face (x = 0) is held [m]: its lower half, and never
    within two spacings of the tool's path (its lowest point at height − depth), through which
    a held particle could not be pushed aside."""
    return min(0.5 * height, height - depth - 2.0 * dx)


def friction_laws_of(case, points):
    """The friction law of each grid point (μ0, q): records.FRICTION rows, case c's at [c]."""
    fr = case.friction
    laws = friction_laws(len(points), mu=fr.mu,
                         law=LAW_COULOMB if fr.law == "coulomb" else LAW_TEMPERATURE)
    laws["mu0"], laws["q"] = [p[0] for p in points], [p[1] for p in points]
    return laws


def build(case, points=None):
    """The cutting scene for the grid points [(μ0, q), …] (default: the case's own friction)."""
    from ..physics.build import make_scalar_physics
    if points is None:
        points = [(case.friction.mu0, case.friction.q)]
    wp, m, jc, tl, cut = (case.workpiece, case.workpiece.material, case.workpiece.material.johnson_cook,
                          case.tool, case.cut)
    height, length = wp.height_mm * 1e-3, wp.length_mm * 1e-3
    depth, l_cut, speed = cut.depth_mm * 1e-3, cut.length_mm * 1e-3, cut.speed_m_per_min / 60.0
    dx = height / (wp.particles_over_height - 1)
    nx = int(round(length / dx)) + 1
    xs, ys = np.arange(nx) * dx, np.arange(wp.particles_over_height) * dx
    X, Y = np.meshgrid(xs, ys)
    x, y = X.ravel(), Y.ravel()
    T_ref = m.reference_temperature_K
    fixed = (y < 0.5 * dx) | (x > xs[-1] - 0.5 * dx) | ((x < 0.5 * dx) & (y < entry_clamp(
        height, depth, dx)))
    flags = np.where(fixed, FIXED_VELOCITY | FIXED_TEMPERATURE, 0).astype(np.int64)
    material = np.full(len(x), WORKPIECE, dtype=np.int64)
    vx = np.zeros(len(x))

    scale = case.numerics.mass_scaling   # inertia ×f, heat capacity per volume unchanged
    workpiece_row = material_row(
        m.density_kg_m3 * scale, m.youngs_modulus_GPa * 1e9, m.poisson_ratio,
        m.conductivity_W_per_mK, m.specific_heat_J_per_kgK / scale,
        (jc.A_MPa * 1e6, jc.B_MPa * 1e6, jc.C, jc.m, jc.n, jc.reference_strain_rate_per_s),
        T_ref, m.melting_temperature_K, m.plastic_heat_fraction)
    tool_row = material_row(tl.density_kg_m3, conductivity=tl.conductivity_W_per_mK,
                            specific_heat=tl.specific_heat_J_per_kgK, T_ref=T_ref,
                            mechanical=False)
    mat = np.array([workpiece_row, tool_row])

    shape = tool_record(tl.rake_angle_deg, tl.clearance_angle_deg, tl.edge_radius_mm * 1e-3)
    y_low = height - depth                              # lowest tool point, workpiece frame
    tip_y = y_low - lowest_point_offset(shape)
    band = np.linspace(y_low, height, 2001) - tip_y
    tip_x = -dx - float(front_x(shape, band).max())     # foremost point one spacing clear
    travel = l_cut + dx
    size = case.thermal_tool_extent_mm() * 1e-3
    if tl.thermal:
        gap_fn = make_scalar_physics("float64").tool_gap
        tx, ty, far = tool_particles(shape, gap_fn, lowest_point_offset(shape), dx, size)
        x, y = np.concatenate([x, tx + tip_x]), np.concatenate([y, ty + tip_y])
        flags = np.concatenate([flags, np.where(far, FIXED_TEMPERATURE, 0) | RIGID_TOOL]).astype(
            np.int64)
        material = np.concatenate([material, np.full(len(tx), TOOL, dtype=np.int64)])
        vx = np.concatenate([vx, np.full(len(tx), speed)])   # moved rigidly: no forces act

    ahead = math.inf if wp.moving_ahead_mm is None else wp.moving_ahead_mm * 1e-3
    rests_ahead = make_scalar_physics("float64").rests_ahead   # as contact_i releases them
    resting = (material == WORKPIECE) & rests_ahead(x, tip_x, ahead)
    flags = np.where(resting, flags | RESTING, flags)
    tool = tool_record(tl.rake_angle_deg, tl.clearance_angle_deg, tl.edge_radius_mm * 1e-3,
                       tip_x0=tip_x, tip_y0=tip_y, speed=speed, moving_ahead=ahead,
                       contact_stiffness=case.numerics.contact_stiffness,
                       heat_fraction=case.friction.heat_fraction,
                       heat_to_tool_fraction=case.friction.heat_to_tool_fraction)

    num = numerics_record(case.numerics, dx)
    conduction = case.numerics.heat_conduction
    options = PhysicsOptions(precision=case.numerics.precision,
                             integrator=case.numerics.integrator,
                             energy_books=case.numerics.energy_books, conduction=conduction,
                             plasticity=True,
                             **artificial_stress_options(case.numerics),
                             gradient_correction=case.numerics.gradient_correction, contact=True,
                             contact_method=case.numerics.contact,
                             contact_slip=case.numerics.contact_slip,
                             return_norm=case.numerics.return_norm)
    dt = mechanical_time_step(case.numerics, num[0]["h"], mat, speed)
    if conduction:
        dt = min(dt, thermal_time_step(case.numerics, dx, mat))
    n_steps = max(int(math.ceil(travel / speed / dt - 1e-9)), 1)
    dt = travel / speed / n_steps

    B, n1 = len(points), len(x)
    rho1 = mat[material, MAT_RHO0]
    margin = 4 * dx
    box = (tip_x - size - margin, -margin, length + margin,
           height + l_cut + size + margin)
    return Scene(
        name=case.name, x=np.tile(x, B), y=np.tile(y, B), vx=np.tile(vx, B), vy=np.zeros(B * n1),
        rho=np.tile(rho1, B), mass=np.tile(rho1 * dx * dx, B), T=np.full(B * n1, T_ref),
        material=np.tile(material, B), flags=np.tile(flags, B),
        case=np.repeat(np.arange(B), n1), mat=mat, num=num, box=box, dx=dx, dt=dt,
        n_steps=n_steps, options=options, n_cases=B, histories=_histories(speed, dx),
        case_params=[{"mu0": float(mu0), "q": float(q)} for mu0, q in points],
        body=np.tile(material, B), tool=tool, friction=friction_laws_of(case, points),
        work_in=lambda st, sel: speed * float(st.cont[IMPX, sel].sum()),
        limits=HealthLimits(spacing_fatal=False), density_scale=scale)


def _histories(speed, dx):
    """Fc, Ft as interval averages (the impulse change since the last row, N/mm), from the
    impulse sums recorded before them; the contact energies (J/m); the workpiece's pieces."""
    def impulse(component):
        return lambda st, sel, t, past: float(st.cont[component, sel].sum())

    def interval_force(name, sign):
        def f(st, sel, t, past):
            times, imp = past["time"], past[name]
            t0, i0 = (times[-2], imp[-2]) if len(times) > 1 else (0.0, 0.0)
            # force on the workpiece per metre of depth; Fc opposes the tool, Ft pushes it up
            return sign * (imp[-1] - i0) / (times[-1] - t0) * 1e-3
        return f

    last = {}   # the row's split, computed once for its eight histories

    def on_face(face, force):
        def f(st, sel, t, past):
            key = (t, int(sel[0]), len(sel))
            if last.get("key") != key:
                last.update(key=key, split=contact_by_face(st, sel, t))
            return last["split"][face][force]
        return f

    def piece(which):
        def f(st, sel, t, past):
            key = (t, int(sel[0]), len(sel))
            if last.get("pieces_key") != key:
                last.update(pieces_key=key, sizes=pieces(st, sel, dx)[0])
            sizes = last["sizes"]
            return float(len(sizes)) if which == "count" else \
                float(sizes[1] if len(sizes) > 1 else 0)
        return f

    faces = {f"{force}_{face}": ("N/mm", on_face(face, force))
             for face in FACES for force in ("Fc", "Ft")}
    faces["rake_contact_length_mm"] = ("mm", on_face("rake", "length_mm"))
    faces["rake_contact_temperature_K"] = ("K", on_face("rake", "T"))
    return {
        "impulse_x": ("N s/m", impulse(IMPX)),
        "impulse_y": ("N s/m", impulse(IMPY)),
        "Fc": ("N/mm", interval_force("impulse_x", 1.0)),
        "Ft": ("N/mm", interval_force("impulse_y", -1.0)),
        "tool_work": ("J/m", lambda st, sel, t, past: speed * past["impulse_x"][-1]),
        "friction_work": ("J/m", lambda st, sel, t, past: float(st.cont[WFR, sel].sum())),
        "contact_work": ("J/m", lambda st, sel, t, past: float(st.cont[WCON, sel].sum())),
        "heat_to_tool": ("J/m", lambda st, sel, t, past: float(st.cont[QTOOL, sel].sum())),
        **faces,
        "pieces": ("1", piece("count")),
        "largest_detached_piece": ("1", piece("largest detached")),
    }


FACES = ("rake", "edge", "flank")


def contact_by_face(st, sel, t):
    """Where the tool force comes from, at this instant: per face (rake above the edge arc, the
    arc, the flank behind it) the contact force on the workpiece (Fc, Ft in N/mm, signs as the
    interval forces), and on the rake the contact's length from the arc (mm) and the mean
    temperature of the particles in contact (K; 0 while none touches)."""
    tool = st.tool[0]
    trx, try_, tfx, tfy = tool["rake_tx"], tool["rake_ty"], tool["flank_tx"], tool["flank_ty"]
    cx, cy = tool["arc_x"], tool["arc_y"]
    fx = st.cont[FNX, sel] + st.cont[FTX, sel]
    fy = st.cont[FNY, sel] + st.cont[FTY, sel]
    touching = (st.cont[FNX, sel] != 0.0) | (st.cont[FNY, sel] != 0.0)
    xr = st.s[X, sel] - (tool["tip_x0"] + tool["speed"] * t) - cx
    yr = st.s[Y, sel] - tool["tip_y0"] - cy
    along_rake, along_flank = xr * trx + yr * try_, xr * tfx + yr * tfy
    where = {"rake": along_rake >= 0.0, "flank": along_flank >= 0.0}
    where["edge"] = ~(where["rake"] | where["flank"])
    out = {}
    for face, mask in where.items():
        m = mask & touching
        out[face] = dict(Fc=float(fx[m].sum()) * 1e-3, Ft=-float(fy[m].sum()) * 1e-3)
    rake = where["rake"] & touching
    out["rake"]["length_mm"] = float(along_rake[rake].max()) * 1e3 if rake.any() else 0.0
    out["rake"]["T"] = float(st.s[T, sel][rake].mean()) if rake.any() else 0.0
    return out
