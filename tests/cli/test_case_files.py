"""Case files: the default case loads; TOML and YAML give one model; bad input is one line, exit 2."""
import pytest
import yaml
from typer.testing import CliRunner

from sphcut_cli.case.load import CaseError, load_case, read_document
from sphcut_cli.cli import app
from tests.conftest import CASES

runner = CliRunner()
DEFAULT = CASES / "ti6al4v.toml"


def test_default_case_holds_table_2():
    c = load_case(DEFAULT)
    m = c.workpiece.material
    assert (m.density_kg_m3, m.youngs_modulus_GPa, m.poisson_ratio) == (4430.0, 110.0, 0.35)
    assert (m.johnson_cook.A_MPa, m.johnson_cook.B_MPa, m.johnson_cook.n) == (862.0, 331.0, 0.35)
    assert c.tool.clearance_angle_deg == 7.0 and c.cut.speed_m_per_min == 318.5
    assert c.sweep.axis("mu0") == [0.1, 0.43, 0.77, 1.1, 1.43]
    assert c.sweep.axis("q") == [0.5, 2.0, 3.5, 5.0, 6.5]
    assert (c.experiment.Fc_N_per_mm, c.experiment.Ft_N_per_mm) == (157.5, 104.2)


def test_toml_and_yaml_forms_load_to_the_same_model(tmp_path):
    doc = read_document(DEFAULT)
    path = tmp_path / "ti.yaml"
    path.write_text(yaml.safe_dump(doc))
    assert load_case(path) == load_case(DEFAULT)


def test_range_form_of_a_grid_axis():
    c = load_case(DEFAULT, ["sweep.q={start = 1.0, stop = 2.0, num = 3}"])
    assert c.sweep.axis("q") == [1.0, 1.5, 2.0]


def test_set_overrides_are_typed():
    c = load_case(DEFAULT, ["cut.speed_m_per_min=200", "numerics.engine=\"cpu\""])
    assert c.cut.speed_m_per_min == 200.0 and c.numerics.engine == "cpu"


BAD = [  # (override or file content, key named in the message, words in the message)
    ("workpiece.material.poisson_rato=0.3", "workpiece.material.poisson_rato", "did you mean 'poisson_ratio'"),
    ("workpiece.material.density_kg_m3=\"heavy\"", "workpiece.material.density_kg_m3", "valid number"),
    ("workpiece.material.density_kg_m3=0.0", "workpiece.material.density_kg_m3", "must be > 0"),
    ("workpiece.material.poisson_ratio=0.6", "workpiece.material.poisson_ratio", "must be < 0.5, got 0.6"),
    ("workpiece.material.poisson_ratio=-1.0", "workpiece.material.poisson_ratio", "must be > -1"),
    ("tool.rake_angle_deg=45.0", "tool.rake_angle_deg", "must be < 45"),
    ("tool.rake_angle_deg=-50.0", "tool.rake_angle_deg", "must be > -45"),
    ("tool.clearance_angle_deg=-1.0", "tool.clearance_angle_deg", "must be >= 0"),
    ("tool.clearance_angle_deg=45.0", "tool.clearance_angle_deg", "must be < 45"),
    ("tool.edge_radius_mm=-0.01", "tool.edge_radius_mm", "must be >= 0"),
    ("cut.depth_mm=0.3", "cut.depth_mm", "must be < workpiece.height_mm"),
    ("cut.length_mm=1.9", "cut.length_mm", "must leave twice the height uncut"),
    ("workpiece.moving_ahead_mm=0.5", "workpiece.moving_ahead_mm", "at least twice the height"),
    ("workpiece.particles_over_height=10", "workpiece.particles_over_height", "4 particles across"),
    ("sweep.mu0=[]", "sweep.mu0", "must not be empty"),
    ("sweep.mu0=[-0.1, 0.5]", "sweep.mu0", "must be >= 0"),
    ("sweep.q=[0.0, 1.0]", "sweep.q", "must be > 0"),
    ("friction.mu0=-0.2", "friction.mu0", "must be >= 0"),
    ("friction.q=0.0", "friction.q", "must be > 0"),
    ("friction.law=\"magic\"", "friction.law", "must be one of"),
    ("numerics.cfl=nan", "numerics.cfl", ""),
    ("scene=\"milling\"", "scene", "unknown scene"),
]


@pytest.mark.parametrize("override, key, words", BAD, ids=[b[1] + ":" + b[0] for b in BAD])
def test_bad_input_is_one_line_naming_file_and_key(override, key, words):
    r = runner.invoke(app, ["run", str(DEFAULT), "--set", override])
    assert r.exit_code == 2, r.output
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.output
    assert f"{DEFAULT}: {key}:" in lines[0] and words in lines[0]


@pytest.mark.parametrize("text, suffix, words", [
    ("name = \"x\"\nscene = [", ".toml", "malformed TOML"),
    ("name: x\nscene: [oops", ".yaml", "malformed YAML (line"),
    ("- a\n- b\n", ".yaml", "table of keys"),
    ("!!python/object/apply:os.system ['echo pwned']", ".yaml", "malformed YAML"),
    ("name = 1", ".json", "unknown case file type"),
])
def test_malformed_files_are_refused(tmp_path, text, suffix, words):
    path = tmp_path / f"case{suffix}"
    path.write_text(text)
    r = runner.invoke(app, ["run", str(path)])
    assert r.exit_code == 2 and words in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_missing_file():
    r = runner.invoke(app, ["run", "no/such/case.toml"])
    assert r.exit_code == 2 and "no/such/case.toml: no such file" in r.stderr


def test_missing_required_key(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('name = "x"\nscene = "orthogonal_cut"\n')
    with pytest.raises(CaseError, match=r"c.toml: workpiece: required key is missing"):
        load_case(path)


def test_help_lists_the_four_commands():
    r = runner.invoke(app, ["--help"])
    assert r.exit_code == 0
    for cmd in ("run", "sweep", "fit", "bench"):
        assert cmd in r.stdout


def test_resolved_case_prints_as_toml_and_reloads(tmp_path):
    r = runner.invoke(app, ["run", str(DEFAULT), "--print-case", "--set", "friction.mu0=0.5"])
    assert r.exit_code == 0
    path = tmp_path / "resolved.toml"
    path.write_text(r.stdout)
    assert load_case(path) == load_case(DEFAULT, ["friction.mu0=0.5"])


def test_sweep_of_a_validation_scene_is_one_line_exit_2():
    plate = CASES / "validation" / "plate.toml"
    r = runner.invoke(app, ["sweep", str(plate)])
    assert r.exit_code == 2 and len(r.stderr.strip().splitlines()) == 1
    assert f"{plate}: scene:" in r.stderr


def test_mass_scaling_is_refused_where_the_answer_is_dynamic():
    assert load_case(DEFAULT, ["numerics.mass_scaling=10.0"]).numerics.mass_scaling == 10.0
    with pytest.raises(CaseError, match=r"numerics.mass_scaling: must be 1 for scene"):
        load_case(CASES / "validation" / "plate.toml", ["numerics.mass_scaling=10.0"])


def test_gradient_correction_is_refused_for_the_cut():
    r = runner.invoke(app, ["run", str(DEFAULT), "--set", "numerics.gradient_correction=true"])
    assert r.exit_code == 2 and len(r.stderr.strip().splitlines()) == 1
    assert f"{DEFAULT}: numerics.gradient_correction: not supported" in r.stderr


def test_heat_share_for_a_thermal_tool_is_refused():
    r = runner.invoke(app, ["run", str(DEFAULT), "--set", "tool.thermal=true",
                            "--set", "friction.heat_to_tool_fraction=0.3"])
    assert r.exit_code == 2 and len(r.stderr.strip().splitlines()) == 1
    assert f"{DEFAULT}: friction.heat_to_tool_fraction: must be 0 with tool.thermal" in r.stderr
