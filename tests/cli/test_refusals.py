"""Cases whose numbers cannot work are refused before they start (exit 2, one line naming the
key and the limit), or warned about when they run but a reader should look twice."""
from typer.testing import CliRunner

from sphcut_cli.cli import app
from tests.conftest import CASES

runner = CliRunner()


def lines(result):
    return [ln for ln in result.output.splitlines() if ln.strip()]


def test_a_time_step_under_a_billionth_of_the_run_is_refused(tmp_path):
    # E = 10⁶ GPa (a modulus typed in MPa where GPa was meant, times a thousand): c_p ≈ 1.6e6 m/s
    # and the plate's 0.6 s would take ~2 × 10⁹ steps
    plate = CASES / "validation" / "plate.toml"
    r = runner.invoke(app, ["run", str(plate), "--out", str(tmp_path),
                            "--set", "plate.material.youngs_modulus_GPa=1e6"])
    assert r.exit_code == 2
    (line,) = lines(r)
    assert line.startswith(f"sphcut: {plate}: numerics.cfl")
    assert "more than 1e+09 is refused" in line
    assert not list(tmp_path.iterdir())


def test_an_incompressible_material_is_refused():
    r = runner.invoke(app, ["run", str(CASES / "ti6al4v-quick.toml"), "--print-case",
                            "--set", "workpiece.material.poisson_ratio=0.5"])
    assert r.exit_code == 2
    (line,) = lines(r)
    assert "workpiece.material.poisson_ratio: must be < 0.5, got 0.5" in line


def test_a_depth_of_cut_under_four_spacings_is_refused():
    r = runner.invoke(app, ["run", str(CASES / "ti6al4v-quick.toml"), "--print-case",
                            "--set", "workpiece.particles_over_height=10"])
    assert r.exit_code == 2
    assert "needs ≥ 4 particles across the depth of cut" in lines(r)[0]


def test_the_kinematic_contact_with_the_predictor_corrector_is_refused():
    def refusal(*sets):
        args = [a for kv in sets for a in ("--set", kv)]
        r = runner.invoke(app, ["run", str(CASES / "ti6al4v-quick.toml"), "--print-case", *args])
        assert r.exit_code == 2
        (line,) = lines(r)
        return line
    kinematic = 'numerics.contact="kinematic"'
    assert ('numerics.contact: "kinematic" needs numerics.integrator = "symplectic_euler"'
            in refusal(kinematic))
    assert 'numerics.contact_slip: "reference_solver" reproduces' in refusal(
        kinematic, 'numerics.integrator="symplectic_euler"',
        'numerics.contact_slip="reference_solver"')


def test_an_edge_sharper_than_a_quarter_spacing_is_warned_about():
    # 17 rows over the quick case's 0.3 mm: dx = 0.01875 mm, a quarter of it 0.0047 mm
    r = runner.invoke(app, ["run", str(CASES / "ti6al4v-quick.toml"), "--print-case",
                            "--set", "tool.edge_radius_mm=0.004"])
    assert r.exit_code == 0
    warning = [ln for ln in lines(r) if "warning" in ln]
    assert warning == [f"sphcut: {CASES / 'ti6al4v-quick.toml'}: warning: tool.edge_radius_mm: "
                       f"0.004 is under a quarter of the particle spacing (0.00469 mm at 17 "
                       f"rows): the particles see a sharp edge"]
