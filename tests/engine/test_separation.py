"""The separation check on states whose answer is known by hand: the strain a uniform stretch
gives a lattice, none for a rigid rotation or a stretch the stress carries, and the pieces of a
workpiece with a block moved off it."""
import math

import numpy as np
import pytest

from sphcut_cli.case.load import load_case
from sphcut_cli.engine.health import HealthLimits, case_index, check_case
from sphcut_cli.engine.separation import initial_bonds, pieces, unborne_strain
from sphcut_cli.physics.layout import MAT, MAT_G, MAT_MECHANICAL, SXX, SYY, SZZ, X, Y
from sphcut_cli.scenes import build_scene
from tests.conftest import CASES


def plate_state():
    scene = build_scene(load_case(CASES / "validation" / "plate.toml"))
    st = scene.state()
    (sel,) = case_index(st, 1)
    return st, sel, scene.dx, initial_bonds(st, sel, scene.dx)


def deform(st, F):
    """x → c + F (x − c), c the centroid (so that the lattice stays in the domain box)."""
    cx, cy = st.s[X].mean(), st.s[Y].mean()
    x, y = st.s[X] - cx, st.s[Y] - cy
    st.s[X], st.s[Y] = cx + F[0, 0] * x + F[0, 1] * y, cy + F[1, 0] * x + F[1, 1] * y


def test_a_uniform_stretch_without_stress_is_all_unborne():
    st, sel, _, bonds = plate_state()
    deform(st, np.diag([1.1, 1.0]))
    _, strain = unborne_strain(st, sel, bonds)
    # log strains (ln 1.1, 0, 0); deviator (2, −1, −1) ln 1.1 / 3; equivalent √(2/3 e:e)
    assert strain == pytest.approx(2.0 / 3.0 * math.log(1.1), rel=1e-9)


def test_a_rigid_rotation_strains_nothing():
    st, sel, _, bonds = plate_state()
    c, s = math.cos(0.7), math.sin(0.7)
    deform(st, np.array([[c, -s], [s, c]]))
    _, strain = unborne_strain(st, sel, bonds)
    assert np.abs(strain).max() < 1e-9


def test_a_stretch_the_stress_carries_is_not_unborne():
    st, sel, _, bonds = plate_state()
    deform(st, np.diag([1.0, 1.1]))
    # the deviatoric stress of that strain: S = 2G e (σ_vm = 3G ε_eq)
    G = st.mat[st.iv[MAT, sel], MAT_G][0]
    e = math.log(1.1) / 3.0
    st.s[SXX], st.s[SYY], st.s[SZZ] = 2 * G * -e, 2 * G * 2 * e, 2 * G * -e
    _, strain = unborne_strain(st, sel, bonds)
    assert np.abs(strain).max() < 1e-9
    limits = HealthLimits(spacing_fatal=False)   # a state never stepped has no nearest distances
    fail = check_case(st, sel, st.grid, 1.0, limits, 0.0, 0.0, 0.0, 0, bonds)
    assert fail is None


def test_unborne_strain_beyond_the_limit_is_a_separation_failure():
    st, sel, dx, bonds = plate_state()
    deform(st, np.diag([1.0, 1.3]))       # 2/3 ln 1.3 = 0.175 > 0.15
    fail = check_case(st, sel, st.grid, dx, HealthLimits(spacing_fatal=False), 0.0, 0.0,
                      1e-3, 7, bonds)
    assert fail.check == "separation" and "0.175 less strain" in fail.message
    assert "limit 0.15" in fail.message and fail.particles


def test_a_block_moved_off_the_workpiece_is_a_piece_of_its_size():
    case = load_case(CASES / "ti6al4v-quick.toml", ["workpiece.length_mm=0.7", "cut.length_mm=0.05"])
    scene = build_scene(case)
    st = scene.state()
    (sel,) = case_index(st, 1)
    wp = sel[st.mat[st.iv[MAT, sel], MAT_MECHANICAL] > 0]    # the tool's particles only conduct
    sizes, _, _ = pieces(st, sel, scene.dx)
    assert list(sizes) == [len(wp)]
    # the 3 × 3 particles at the top far corner, lifted 5 spacings off the surface
    row, col = np.round(st.s[Y, wp] / scene.dx), np.round(st.s[X, wp] / scene.dx)
    block = wp[np.isin(row, np.unique(row)[-3:]) & np.isin(col, np.unique(col)[-3:])]
    assert len(block) == 9
    st.s[Y, block] += 5 * scene.dx
    sizes, _, _ = pieces(st, sel, scene.dx)
    assert list(sizes) == [len(wp) - 9, 9]
    limits = HealthLimits(spacing_fatal=False, max_detached_particles=8)
    fail = check_case(st, sel, st.grid, scene.dx, limits, 0.0, 0.0, 0.0, 0)
    assert fail.check == "separation" and "a piece of 9 particles" in fail.message
    limits = HealthLimits(spacing_fatal=False, max_detached_particles=9)
    assert check_case(st, sel, st.grid, scene.dx, limits, 0.0, 0.0, 0.0, 0) is None


def test_a_particle_gone_to_nan_is_no_piece_and_the_check_names_it():
    case = load_case(CASES / "ti6al4v-quick.toml", ["workpiece.length_mm=0.7", "cut.length_mm=0.05"])
    scene = build_scene(case)
    st = scene.state()
    (sel,) = case_index(st, 1)
    wp = sel[st.mat[st.iv[MAT, sel], MAT_MECHANICAL] > 0]
    st.s[X, wp[5]] = np.nan
    sizes, _, _ = pieces(st, sel, scene.dx)
    assert list(sizes) == [len(wp) - 1]
    fail = check_case(st, sel, st.grid, scene.dx, HealthLimits(spacing_fatal=False), 0.0, 0.0,
                      0.0, 0)
    assert fail.check == "non_finite" and "1 particle" in fail.message
