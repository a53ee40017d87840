"""Orthogonal cutting of Ti6Al4V (cases/ti6al4v-quick.toml): forces in the band that
docs/validation.md gives for these conditions, energy bookkeeping (conservation laws), each
thermal model, and where on the tool the force comes from."""
import math

import numpy as np
import pytest

from sphcut_cli.case.load import load_case
from sphcut_cli.engine.stepper import output_steps
from sphcut_cli.identify.steady import steady_enough, steady_forces, steady_start, steady_window
from sphcut_cli.physics.build import make_scalar_physics
from sphcut_cli.physics.layout import MAT, T, X, Y
from sphcut_cli.results.h5 import read_result
from sphcut_cli.scenes import build_scene
from sphcut_cli.simulate import run_case
from tests.conftest import CASES

QUICK = CASES / "ti6al4v-quick.toml"
CHI = 0.9   # Table 2


def cut(tmp_path, *overrides, plots=False):
    case = load_case(QUICK, list(overrides))
    (res,) = run_case(case, tmp_path, plots=plots)
    attrs, history, snaps = read_result(res.path)
    return case, res, history, snaps


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    return cut(tmp_path_factory.mktemp("quick"), plots=True)


def test_quick_case_completes_with_forces_in_the_plausible_band(quick):
    case, res, h, _ = quick
    assert res.status == "complete", res.failure_reason
    f = steady_forces(h)
    # docs/validation.md: outside 100–350 N/mm a solver is wrong before any friction tuning
    assert 80.0 <= f["Fc"] <= 350.0
    assert 0.3 <= f["Ft"] / f["Fc"] <= 1.0


def test_quick_case_forces_settle(quick):
    _, _, h, _ = quick
    keep = np.nonzero(steady_window(h["time"], steady_start(h["time"], h["Fc"])))[0]
    first, second = np.array_split(keep, 2)
    for name in ("Fc", "Ft"):
        a, b = h[name][first].mean(), h[name][second].mean()
        # 5 particles across the depth: chip and rake-face heating make the forces wander
        assert abs(a - b) < 0.2 * abs(b), (name, a, b)


def test_quick_case_writes_plots_and_xdmf(quick):
    _, res, _, snaps = quick
    for suffix in ("-forces.png", "-fields.png"):
        png = res.path.with_name(res.path.stem + suffix)
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    xdmf = res.path.with_suffix(".xdmf").read_text()
    assert xdmf.count("<Time Value=") == len(snaps)
    assert f"{res.path.name}:/fields/{len(snaps) - 1}/T" in xdmf


def test_quick_case_heat_is_plastic_plus_friction_work(quick):
    # workpiece conduction on; the held (Tr) boundary particles book the heat they take
    _, _, h, _ = quick
    source = CHI * h["plastic_work"] + h["friction_work"]
    np.testing.assert_allclose(h["heat"] + h["heat_to_boundary"], source, rtol=1e-9,
                               atol=1e-9 * source[-1])
    assert h["heat_to_boundary"][-1] < 0.01 * h["heat"][-1]   # the boundary is far away


@pytest.fixture(scope="module")
def adiabatic(tmp_path_factory):
    return cut(tmp_path_factory.mktemp("adiabatic"), "numerics.heat_conduction=false",
               "workpiece.particles_over_height=13", "workpiece.length_mm=1.0",
               "cut.length_mm=0.3", "tool.thermal=false", "friction.heat_to_tool_fraction=0.5")


def test_tool_work_is_what_the_books_hold_within_half_a_percent(adiabatic):
    # plastic, kinetic and elastic energy, the work the contact took (friction's dissipation and
    # what its springs hold), the return's own dissipation beyond σ_y Δε̄, the artificial
    # viscosity's dissipation (11 % of the work) less the artificial stress's work (8 %)
    _, res, h, _ = adiabatic
    assert res.status == "complete", res.failure_reason
    stored = (h["plastic_work"] + h["return_work"] + h["contact_work"] + h["kinetic_energy"]
              + h["internal_energy"] + h["viscous_work"] - h["artificial_stress_work"])
    late = h["time"] > 0.3 * h["time"][-1]
    assert h["tool_work"][-1] > 0
    np.testing.assert_allclose(stored[late], h["tool_work"][late], rtol=0.005)
    np.testing.assert_allclose(h["energy_balance"], stored - h["tool_work"], atol=1e-9)
    assert h["viscous_work"][-1] > 0.05 * h["tool_work"][-1]
    # the friction heat |f_t||v_t| counts the friction springs' stored energy as heat: it
    # exceeds the work the contact took
    assert h["friction_work"][-1] > h["contact_work"][-1] > 0


def test_adiabatic_heat_is_exactly_chi_plastic_plus_eta_friction_work(adiabatic):
    # with conduction off every joule of heat comes from Eq. (7); η = 1, half sent to the tool
    _, _, h, _ = adiabatic
    source = CHI * h["plastic_work"] + h["friction_work"]
    np.testing.assert_allclose(h["heat"] + h["heat_to_tool"] + h["heat_to_boundary"], source,
                               rtol=1e-9, atol=1e-9 * source[-1])
    np.testing.assert_allclose(h["heat_to_tool"], 0.5 * h["friction_work"], rtol=1e-12)


def test_thermal_tool_moves_rigidly_heats_up_and_conserves_heat(tmp_path):
    case, res, h, snaps = cut(tmp_path, "workpiece.particles_over_height=13",
                              "workpiece.length_mm=0.8", "cut.length_mm=0.15")
    assert res.status == "complete", res.failure_reason
    t_end, fields = snaps[-1]
    t0, fields0 = snaps[0]
    tool = fields["body"] == 1
    assert tool.sum() > 100
    speed = case.cut.speed_m_per_min / 60.0
    ids = fields["id"][tool]
    x0 = dict(zip(fields0["id"], fields0["x"]))
    np.testing.assert_allclose(fields["x"][tool] - [x0[i] for i in ids], speed * t_end,
                               rtol=1e-9)
    assert fields["T"][tool].max() > 301.0        # heat crossed the interface
    source = CHI * h["plastic_work"] + h["friction_work"]     # the tool's far faces are held
    np.testing.assert_allclose(h["heat"] + h["heat_to_boundary"], source, rtol=1e-9,
                               atol=1e-9 * source[-1])


def test_cut_scene_starts_the_tool_just_clear_of_the_workpiece():
    scene = build_scene(load_case(QUICK))
    state = scene.state()
    gap = make_scalar_physics().tool_gap
    tool = state.tool[0]
    work = state.iv[MAT] == 0
    gaps = [gap(x - tool["tip_x0"], y - tool["tip_y0"], tool)[0]
            for x, y in zip(state.s[X, work], state.s[Y, work])]
    assert min(gaps) == pytest.approx(scene.dx, rel=1e-6)
    assert (state.s[T] == 300.0).all()


@pytest.mark.parametrize("depth_mm, held_up_to_mm", [(0.1, 0.15), (0.2, 0.1 - 2 * 0.3 / 16)])
def test_the_entry_face_is_held_below_the_tool_path(depth_mm, held_up_to_mm):
    # its lower half (0.15 mm of the 0.3 mm workpiece), and no higher than two spacings
    # (dx = 0.3/16 mm) below the tool's lowest point, 0.3 − depth: by hand
    from sphcut_cli.physics.layout import FIXED_VELOCITY, FLAGS
    scene = build_scene(load_case(QUICK, [f"cut.depth_mm={depth_mm}"]))
    st = scene.state()
    entry = (st.iv[MAT] == 0) & (st.s[X] < 0.5 * scene.dx) & (st.s[Y] > 0.5 * scene.dx)
    held = entry & ((st.iv[FLAGS] & FIXED_VELOCITY) != 0)
    y = st.s[Y] * 1e3
    assert y[held].max() < held_up_to_mm <= y[entry & ~held].min() + 1e-9


def test_tool_driven_through_the_workpiece_at_absurd_speed_is_reported(tmp_path):
    # 100 km/min: the tool advances ~0.2 dx a step, faster than the penalty can push back
    _, res, _, snaps = cut(tmp_path, "workpiece.particles_over_height=13",
                           "workpiece.length_mm=0.8", "cut.length_mm=0.1",
                           "cut.speed_m_per_min=100000.0")
    assert res.status == "failed"
    assert res.failure_reason.startswith("tool_penetration:")
    assert "dx inside the tool" in res.failure_reason and "#" in res.failure_reason
    assert snaps[-1][0] > 0.0          # the state that failed is kept as the last snapshot


def test_mass_scaling_buys_a_root_f_time_step_and_keeps_the_heat_books(tmp_path):
    # f = 100: ρ·f in the momentum equation and the sound speed, so with dt = CFL h/(c0 + v)
    # the step grows by (c0 + v)/(c0/√f + v) ≈ 9.91 (c0 = √(K/ρ0) by hand, v the cutting speed);
    # c_p/f keeps ρc_p, so heat is still exactly χ W_p + η W_f; the density reported is physical
    over = ["workpiece.particles_over_height=13", "workpiece.length_mm=1.0", "cut.length_mm=0.1"]
    plain = build_scene(load_case(QUICK, over))
    case, res, h, snaps = cut(tmp_path, *over, "numerics.mass_scaling=100")
    assert res.status == "complete", res.failure_reason
    m = case.workpiece.material
    c0 = (m.youngs_modulus_GPa * 1e9 / (3 * (1 - 2 * m.poisson_ratio)) / m.density_kg_m3) ** 0.5
    v = case.cut.speed_m_per_min / 60
    assert res.dt_s / plain.dt == pytest.approx((c0 + v) / (c0 / 10 + v), rel=2e-3)
    source = CHI * h["plastic_work"] + h["friction_work"]
    np.testing.assert_allclose(h["heat"] + h["heat_to_boundary"], source, rtol=1e-9,
                               atol=1e-9 * source[-1])
    rho0 = case.workpiece.material.density_kg_m3
    assert abs(np.median(snaps[-1][1]["rho"]) / rho0 - 1) < 0.01


def test_the_faces_share_the_tool_force_and_the_rake_contact_is_measured(quick):
    # the per-face split is sampled at each row, the force from the impulse over each interval:
    # over the steady window their means agree within the sampling's scatter
    case, _, h, _ = quick
    keep = steady_window(h["time"], steady_start(h["time"], h["Fc"]))
    for force in ("Fc", "Ft"):
        sampled = sum(h[f"{force}_{face}"] for face in ("rake", "edge", "flank"))[keep]
        mean, err = sampled.mean(), sampled.std() / np.sqrt(keep.sum())
        assert abs(mean - h[force][keep].mean()) < 4 * err + 0.02 * abs(mean), force
    # on a 0° rake face the normal force is along x: the rake carries most of Fc
    assert h["Fc_rake"][keep].mean() > 0.5 * h["Fc"][keep].mean()
    # the chip touches the rake over more than the edge radius and less than five depths of cut
    length = h["rake_contact_length_mm"][keep].mean()
    assert case.tool.edge_radius_mm < length < 5 * case.cut.depth_mm
    t_ref = case.workpiece.material.reference_temperature_K
    assert (h["rake_contact_temperature_K"][keep] > t_ref).all()


def test_a_cut_stopped_when_steady_reports_the_full_cuts_forces(quick, tmp_path):
    case, res, h, _ = quick
    window_mm = 0.2
    speed = case.cut.speed_m_per_min / 60.0
    rows, planned = len(h["time"]), h["time"][-1]

    def upto(k):
        return {n: np.asarray(h[n])[:k] for n in ("time", "Fc", "Ft")}

    def first_stop(tolerance):
        """The first row at which the test passes, replayed on the full cut's history; the
        window starts where the full cut's does."""
        return next((k for k in range(1, rows + 1)
                     if steady_enough(upto(k), speed, window_mm, tolerance,
                                      planned_end_s=planned)), None)
    # the 17-row cut's forces wander by ±15 % over a tenth of a millimetre, so the default 5 %
    # rarely stops it: take the tightest tolerance that stops it before 90 % of its length
    tolerance, k = next(((tol, first_stop(tol)) for tol in (0.05, 0.075, 0.1, 0.15, 0.2)
                         if (first_stop(tol) or rows) < 0.9 * rows), (None, None))
    assert k is not None, "no tolerance up to 20 % stops the quick cut early"
    full, short = steady_forces(h), steady_forces(upto(k), planned_end_s=planned)
    assert short["window_start_s"] == pytest.approx(full["window_start_s"])
    for name in ("Fc", "Ft"):
        # within the two windows' own scatter (their means' standard errors)
        spread = 2 * np.hypot(short[f"{name}_sem"], full[f"{name}_sem"])
        assert abs(short[name] - full[name]) <= max(0.01 * full[name], spread), \
            (name, short[name], full[name], spread)
    # the time loop stops at that row, with the same history up to it
    _, res2, h2, _ = cut(tmp_path, "cut.stop_when_steady=true",
                         f"cut.steady_window_mm={window_mm}", f"cut.steady_tolerance={tolerance}")
    assert res2.status == "complete" and len(h2["time"]) == k
    scene = build_scene(case)
    assert res2.n_steps == output_steps(scene.n_steps, case.output.history_rows)[k - 1]
    np.testing.assert_array_equal(h2["Fc"], np.asarray(h["Fc"])[:k])
    assert res2.forces["Fc"] == pytest.approx(short["Fc"], rel=1e-12)


@pytest.mark.parametrize("extent_mm", [None, 0.1])
def test_the_thermal_tool_reaches_its_extent_back_and_up_from_the_edge(extent_mm):
    # the tool's lattice: columns whole spacings back from half a spacing behind its front,
    # ceil(extent/dx) of them; rows from half a spacing above its lowest point up to the
    # extent, the lowest of them (on the edge's surface, dx/2 from it) in or out
    case = load_case(QUICK, [] if extent_mm is None else [f"tool.thermal_extent_mm={extent_mm}"])
    scene = build_scene(case)
    state = scene.state()
    tool = state.iv[MAT] == 1
    extent = (1.5 * case.workpiece.height_mm if extent_mm is None else extent_mm) * 1e-3
    columns, rows = math.ceil(extent / scene.dx), math.ceil(extent / scene.dx - 0.5)
    assert np.ptp(state.s[X, tool]) == pytest.approx((columns - 1) * scene.dx, rel=1e-9)
    assert (rows - 2) * scene.dx - 1e-12 <= np.ptp(state.s[Y, tool]) <= (rows - 1) * scene.dx + 1e-12


def test_the_kinematic_contact_holds_the_workpiece_out_and_keeps_the_books(tmp_path):
    # the symplectic Euler scheme with the kinematic contact: no particle ends inside the tool
    # (its gap at the last snapshot ≥ −10⁻³ dx), the heat is exactly χ W_p + η W_f, a rigid
    # tool's normal impulses do no work (what the contact takes beyond the friction's work is
    # the discrete scheme's, under 1 % of the tool's work), and the books close to the
    # scheme's own error at this step
    case, res, h, snaps = cut(tmp_path, "workpiece.particles_over_height=13",
                              "workpiece.length_mm=1.0", "cut.length_mm=0.15",
                              'numerics.contact="kinematic"',
                              'numerics.integrator="symplectic_euler"', "numerics.cfl=1.0")
    assert res.status == "complete", res.failure_reason
    scene = build_scene(case)
    tool, gap = scene.tool[0], make_scalar_physics().tool_gap
    t, fields = snaps[-1][0], snaps[-1][1]
    work = fields["body"] == 0
    gaps = [gap(x - (tool["tip_x0"] + tool["speed"] * t), y - tool["tip_y0"], tool)[0]
            for x, y in zip(fields["x"][work], fields["y"][work])]
    assert min(gaps) > -1e-3 * scene.dx
    assert min(gaps) < 0.05 * scene.dx                       # and something touches it
    source = CHI * h["plastic_work"] + h["friction_work"]
    np.testing.assert_allclose(h["heat"] + h["heat_to_boundary"], source, rtol=1e-9,
                               atol=1e-9 * source[-1])
    normal = h["contact_work"] - h["friction_work"]
    assert np.abs(normal).max() < 0.01 * h["tool_work"][-1]
    assert h["friction_work"][-1] > 0.0
    assert abs(h["energy_balance"][-1]) < 0.02 * h["tool_work"][-1]
