"""Heat conduction in a strip: a face stepped to T_s (heat_step), or two bodies in contact
(heat_contact, the tool–chip interface). Mechanics off.

The strip's sides are adiabatic walls and the stepped face a fixed-temperature face, both made by
the image method: ghost layers beyond them take their temperature from the mirror particle inside
(even beyond a wall, odd beyond the face), so the Laplacian sees a full support everywhere. With a
truncated kernel instead, the rows along the sides conduct along the strip too slowly (an O(1)
error there, O(dx/width) over the strip: 3.3 % L2 error at 10 µm in a 0.1 mm strip).
"""
import numpy as np

from ..physics.build import PhysicsOptions
from ..physics.layout import FIXED_TEMPERATURE, FIXED_VELOCITY, MIRROR_ODD
from .common import (
    lattice_index, material_row, numerics_record, square_lattice, uniform_scene,
)
from .time_step import thermal_time_step

GHOST_LAYERS = 3  # ≥ the kernel support 2h = 3 dx: no particle inside sees past the ghosts
GHOST_BODY = -1   # `body` of a ghost particle in the result file


def _thermal(m):
    return material_row(m.density_kg_m3, conductivity=m.conductivity_W_per_mK,
                        specific_heat=m.specific_heat_J_per_kgK, mechanical=False)


def mirror_ghosts(x, y, dx, width, face=None):
    """(mirror, odd): for each particle of a lattice that extends GHOST_LAYERS past the walls
    y = 0 and y = width (and past a face x = face, to x < face), the index of the particle it
    reflects (−1 for particles of the body and for the face layer itself) and whether the
    reflection crosses the face (odd)."""
    xr, yr = x.copy(), np.where(y < 0, -y, np.where(y > width, 2 * width - y, y))
    odd = np.zeros(len(x), dtype=bool)
    if face is not None:
        behind = x < face - 0.25 * dx
        xr = np.where(behind, 2 * face - x, x)
        odd = behind
    find = lattice_index(x, y, dx)
    reflected = (xr != x) | (yr != y)
    mirror = np.full(len(x), -1, dtype=np.int64)
    for k in np.nonzero(reflected)[0]:
        mirror[k] = find(xr[k], yr[k])
    return mirror, odd


def build(case):
    ht = case.heat
    dx = ht.spacing_m
    num = numerics_record(case.numerics, dx)
    options = PhysicsOptions(precision=case.numerics.precision,
                             integrator=case.numerics.integrator, mechanics=False, conduction=True,
                             plasticity=False, artificial_stress=False, mirror_ghosts=True)
    fixed = FIXED_VELOCITY
    pad = GHOST_LAYERS * dx
    if case.scene == "heat_step":
        # the face layer sits on x = 0, where the exact solution has T_s; the ghost layers at
        # x = −dx, −2dx show 2T_s − T of the particles at +dx, +2dx
        x, y = square_lattice(-(GHOST_LAYERS - 0.5) * dx, ht.length_m + 0.5 * dx, -pad,
                              ht.width_m + pad, dx)
        mirror, odd = mirror_ghosts(x, y, dx, ht.width_m, face=0.0)
        mat = np.array([_thermal(ht.material)])
        material = np.zeros(len(x), dtype=np.int64)
        held = x < 0.5 * dx
        T = np.where(held, ht.face_temperature_K, ht.initial_temperature_K)
        box = (-(GHOST_LAYERS + 2) * dx, -pad - 2 * dx, ht.length_m + 2 * dx,
               ht.width_m + pad + 2 * dx)
    else:
        half = 0.5 * ht.length_m
        x, y = square_lattice(-half, half, -pad, ht.width_m + pad, dx)
        mirror, odd = mirror_ghosts(x, y, dx, ht.width_m)
        mat = np.array([_thermal(ht.material), _thermal(ht.second_material)])
        material = (x > 0).astype(np.int64)
        T = np.where(x > 0, ht.second_temperature_K, ht.face_temperature_K)
        held = np.zeros(len(x), dtype=bool)
        box = (-half - 2 * dx, -pad - 2 * dx, half + 2 * dx, ht.width_m + pad + 2 * dx)
    ghost = mirror >= 0
    flags = (fixed | np.where(held | ghost, FIXED_TEMPERATURE, 0)
             | np.where(odd, MIRROR_ODD, 0)).astype(np.int64)
    body = np.where(ghost, GHOST_BODY, material)
    dt = thermal_time_step(case.numerics, dx, mat)
    return uniform_scene(case.name, x, y, dx, mat, material, num, options, dt, ht.end_time_s,
                         box, fields=dict(T=T, flags=flags), mirror=mirror, body=body)
