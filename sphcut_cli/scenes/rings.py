"""Two colliding rubber rings (Gray, Monaghan & Swift 2001), elastic, each its own body."""
import numpy as np

from ..physics.build import PhysicsOptions
from ..physics.layout import M, PID, VX
from .common import (
    artificial_stress_options, material_row, numerics_record, uniform_scene,
)
from .time_step import mechanical_time_step


def ring_lattice(r_in, r_out, dx):
    """Square-lattice points inside the annulus r_in < r < r_out, centred at the origin."""
    n = int(np.ceil(r_out / dx))
    g = (np.arange(-n, n) + 0.5) * dx
    X, Y = np.meshgrid(g, g)
    r = np.hypot(X, Y)
    keep = (r > r_in) & (r < r_out)
    return X[keep], Y[keep]


def build(case):
    rg, m = case.rings, case.rings.material
    dx = rg.spacing_m
    xr, yr = ring_lattice(rg.inner_radius_m, rg.outer_radius_m, dx)
    n1 = len(xr)
    x = np.concatenate([xr - rg.centre_offset_m, xr + rg.centre_offset_m])
    y = np.concatenate([yr, yr])
    vx = np.concatenate([np.full(n1, rg.speed_m_per_s), np.full(n1, -rg.speed_m_per_s)])
    body = np.repeat([0, 1], n1)
    mat = np.array([material_row(m.density_kg_m3, m.youngs_modulus_GPa * 1e9, m.poisson_ratio)])
    num = numerics_record(case.numerics, dx)
    options = PhysicsOptions(precision=case.numerics.precision,
                             integrator=case.numerics.integrator,
                             energy_books=case.numerics.energy_books, conduction=False,
                             plasticity=False,
                             **artificial_stress_options(case.numerics),
                             gradient_correction=case.numerics.gradient_correction)
    dt = mechanical_time_step(case.numerics, num[0]["h"], mat, rg.speed_m_per_s)
    span = rg.centre_offset_m + rg.outer_radius_m
    room = 3.0 * span
    box = (-room, -room, room, room)

    def com_vx(ring):
        def f(st, sel, t, past):
            on = (st.iv[PID, sel] >= ring * n1) & (st.iv[PID, sel] < (ring + 1) * n1)
            idx = sel[on]
            return float((st.s[M, idx] * st.s[VX, idx]).sum() / st.s[M, idx].sum())
        return f

    return uniform_scene(case.name, x, y, dx, mat, np.zeros(len(x), dtype=np.int64), num,
                         options, dt, rg.end_time_s, box, fields=dict(vx=vx, body=body),
                         histories={"com_vx_left": ("m/s", com_vx(0)),
                                    "com_vx_right": ("m/s", com_vx(1))})
