"""Heat conduction in a strip: a face stepped to T_s (heat_step), or two bodies in contact
(heat_contact, the tool–chip interface). Mechanics off; sides adiabatic."""
import numpy as np

from ..physics.build import PhysicsOptions
from ..physics.layout import FIXED_TEMPERATURE, FIXED_VELOCITY
from .common import material_row, numerics_row, square_lattice, thermal_time_step, uniform_scene

FACE_LAYERS = 3  # fixed-temperature layers: the kernel support (2h ≤ 3 dx) sees no free edge


def _thermal(m):
    return material_row(m.density_kg_m3, conductivity=m.conductivity_W_per_mK,
                        specific_heat=m.specific_heat_J_per_kgK, mechanical=False)


def build(case):
    ht = case.heat
    dx = ht.spacing_m
    num = numerics_row(case.numerics, dx)
    options = PhysicsOptions(precision=case.numerics.precision, mechanics=False, conduction=True,
                             plasticity=False, artificial_stress=False)
    fixed = FIXED_VELOCITY
    if case.scene == "heat_step":
        # the outermost held layer sits on the face x = 0, where the exact solution has T_s;
        # held layers at x = −2dx, −dx, 0 (a cell-centred lattice would hold T_s at −dx/2 and
        # shift the whole profile by half a spacing: a first-order error in dx)
        x, y = square_lattice(-(FACE_LAYERS - 0.5) * dx, ht.length_m + 0.5 * dx, 0.0,
                              ht.width_m, dx)
        mat = np.array([_thermal(ht.material)])
        material = np.zeros(len(x), dtype=np.int64)
        face = x < 0.5 * dx
        T = np.where(face, ht.face_temperature_K, ht.initial_temperature_K)
        flags = np.where(face, fixed | FIXED_TEMPERATURE, fixed).astype(np.int64)
        box = (-(FACE_LAYERS + 2) * dx, -2 * dx, ht.length_m + 2 * dx, ht.width_m + 2 * dx)
    else:
        half = 0.5 * ht.length_m
        x, y = square_lattice(-half, half, 0.0, ht.width_m, dx)
        mat = np.array([_thermal(ht.material), _thermal(ht.second_material)])
        material = (x > 0).astype(np.int64)
        T = np.where(x > 0, ht.second_temperature_K, ht.face_temperature_K)
        flags = np.full(len(x), fixed, dtype=np.int64)
        box = (-half - 2 * dx, -2 * dx, half + 2 * dx, ht.width_m + 2 * dx)
    dt = thermal_time_step(case.numerics, dx, mat)
    return uniform_scene(case.name, x, y, dx, mat, material, num, options, dt, ht.end_time_s,
                         box, fields=dict(T=T, flags=flags))
