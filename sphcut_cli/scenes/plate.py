"""Oscillating cantilever plate (Gray, Monaghan & Swift 2001): clamp at x < 0, free length L."""
import math

import numpy as np

from ..physics.build import PhysicsOptions
from ..physics.layout import (
    FIXED_VELOCITY, IMAGE_GHOST, IMAGE_PARTNER, MAT_K, MAT_RHO0, PID, Y,
)
from .common import (
    artificial_stress_options, lattice_index, material_row, numerics_record, square_lattice,
    uniform_scene,
)
from .time_step import mechanical_time_step

KL = 1.875  # first cantilever mode


def mode_velocity(x, L, tip_speed):
    """Initial v_y(x) of the first cantilever mode, normalised so that v_y(L) = tip_speed [m/s]."""
    k = KL / L
    M = math.sin(KL) + math.sinh(KL)
    N = math.cos(KL) + math.cosh(KL)
    Q = 2.0 * (math.cos(KL) * math.sinh(KL) - math.sin(KL) * math.cosh(KL))
    shape = lambda s: (M * (np.cos(k * s) - np.cosh(k * s)) - N * (np.sin(k * s) - np.sinh(k * s))) / Q
    return tip_speed * shape(x) / shape(L)


def thin_plate_period(L, H, E, nu, rho):
    """Plane-strain thin-plate period T = 2π/ω, ω² = E H² k⁴/(12 ρ (1 − ν²)) [s]."""
    k = KL / L
    omega = math.sqrt(E * H * H * k ** 4 / (12.0 * rho * (1.0 - nu * nu)))
    return 2.0 * math.pi / omega


def face_images(x, y, dx, support):
    """(mirror, ghost): the held particles within one support of the face x = 0 (ghost) and
    their mirror images x → −x, linked both ways (mirror: the other's index, else −1)."""
    find = lattice_index(x, y, dx)
    ghost = (x < 0) & (x > -support)
    mirror = np.full(len(x), -1, dtype=np.int64)
    for k in np.nonzero(ghost)[0]:
        partner = find(-x[k], y[k])
        mirror[k], mirror[partner] = partner, k
    return mirror, ghost


def build(case):
    p, m = case.plate, case.plate.material
    dx = p.thickness_m / p.particles_over_thickness
    clamp = p.clamp_length_fraction * p.length_m
    x, y = square_lattice(-clamp, p.length_m, -0.5 * p.thickness_m, 0.5 * p.thickness_m, dx)
    mat = np.array([material_row(m.density_kg_m3, m.youngs_modulus_GPa * 1e9, m.poisson_ratio)])
    c0 = math.sqrt(mat[0, MAT_K] / mat[0, MAT_RHO0])
    vy = np.where(x > 0, mode_velocity(np.maximum(x, 0.0), p.length_m, p.tip_speed_fraction * c0), 0.0)
    flags = np.where(x < 0, FIXED_VELOCITY, 0).astype(np.int64)
    num = numerics_record(case.numerics, dx)
    mirror = np.full(len(x), -1, dtype=np.int64)
    if p.clamp_face_images:
        mirror, ghost = face_images(x, y, dx, 2 * case.numerics.h_over_dx * dx)
        flags |= np.where(ghost, IMAGE_GHOST, np.where(mirror >= 0, IMAGE_PARTNER, 0))
    options = PhysicsOptions(precision=case.numerics.precision,
                             integrator=case.numerics.integrator,
                             energy_books=case.numerics.energy_books, conduction=False,
                             plasticity=False,
                             **artificial_stress_options(case.numerics),
                             gradient_correction=case.numerics.gradient_correction,
                             image_ghosts=p.clamp_face_images)
    dt = mechanical_time_step(case.numerics, num[0]["h"], mat, float(np.abs(vy).max()))
    margin = 0.5 * p.length_m
    box = (-clamp - 4 * dx, -p.length_m, p.length_m + margin, p.length_m)
    tip = np.nonzero(x > p.length_m - dx)[0]
    y_tip0 = float(y[tip].mean())

    def tip_y(st, sel, t, past):
        at = np.isin(st.iv[PID, sel], tip)
        return float(st.s[Y, sel[at]].mean()) - y_tip0

    return uniform_scene(case.name, x, y, dx, mat, np.zeros(len(x), dtype=np.int64), num,
                         options, dt, p.end_time_s, box,
                         fields=dict(vy=vy, flags=flags), mirror=mirror,
                         histories={"tip_y": ("m", tip_y)})
