"""Several measured tests in a case: the [[experiments]] keys checked like every other key, the
grid swept at a test's own conditions, the joint fit, and `sphcut predict` on a tiny cut."""
import json

import pytest
from typer.testing import CliRunner

from sphcut_cli.case.load import CaseError, load_case
from sphcut_cli.cli import app
from sphcut_cli.predict import band_points
from tests.conftest import CASES

runner = CliRunner()
SPEEDS = CASES / "ti6al4v-speeds.toml"
TINY = ["--set", "workpiece.length_mm=0.7", "--set", "cut.length_mm=0.05",
        "--set", "output.history_rows=20", "--set", "output.snapshots=1"]
GRID = ["--set", "sweep.mu0=[0.2, 0.8]", "--set", "sweep.q=[1.0, 5.0]"]


def two_tests(tmp_path, **change):
    """The speeds case with two tests: A (fitted) at 318.5 m/min, B (predicted) at 199.9."""
    text = SPEEDS.read_text().split("[[experiments]]")[0]
    tests = [dict(name="A", speed_m_per_min=318.5, depth_mm=0.1, edge_radius_mm=0.028,
                  Fc_N_per_mm=150.0, Ft_N_per_mm=60.0, Fc_uncertainty_N_per_mm=3.0,
                  Ft_uncertainty_N_per_mm=5.0, fit=True),
             dict(name="B", speed_m_per_min=199.9, depth_mm=0.1, edge_radius_mm=0.02,
                  Fc_N_per_mm=170.0, Ft_N_per_mm=80.0, fit=False)]
    for k, v in change.items():
        tests[1][k] = v
    for t in tests:
        text += "\n[[experiments]]\n" + "".join(
            f"{k} = {json.dumps(v)}\n" for k, v in t.items())
    path = tmp_path / "two.toml"
    path.write_text(text)
    return path


def test_the_shipped_tests_each_run_at_their_own_conditions():
    case = load_case(SPEEDS)
    assert len(case.experiments) == 8 and case.experiment is None
    assert [e.name for e in case.experiments if e.fit] == ["V0061", "V0458"]
    sub = case.for_experiment(case.experiments[2])     # V0458: 199.9 m/min, edge 38.2 µm
    assert sub.name == "ti6al4v-speeds-V0458"
    assert (sub.cut.speed_m_per_min, sub.cut.depth_mm, sub.tool.edge_radius_mm) == \
        (199.9, 0.1, 0.0382)
    assert (sub.experiment.Fc_N_per_mm, sub.experiment.Ft_N_per_mm) == (192.7, 137.2)
    assert sub.experiments == [] and sub.workpiece == case.workpiece


@pytest.mark.parametrize("change, key", [
    (dict(name="A"), "experiments: names must be distinct, 'A' is given twice"),
    (dict(depth_mm=0.05), "experiments[1] (B): workpiece.particles_over_height: needs ≥ 4 "
                          "particles across the depth of cut"),
    (dict(speed_m_per_min=-1.0), "experiments.1.speed_m_per_min"),
    (dict(feed_mm=0.1), "experiments.1.feed_mm"),
])
def test_a_bad_test_is_a_one_line_error_naming_it(tmp_path, change, key):
    path = two_tests(tmp_path, **change)
    with pytest.raises(CaseError) as e:
        load_case(path)
    assert key in str(e.value) and "\n" not in str(e.value)
    r = runner.invoke(app, ["sweep", str(path), "--out", str(tmp_path / "o")])
    assert r.exit_code == 2 and "Traceback" not in r.output


def test_one_experiment_and_several_are_not_given_together(tmp_path):
    path = two_tests(tmp_path)
    path.write_text(path.read_text() + "\n[experiment]\nFc_N_per_mm = 1.0\nFt_N_per_mm = 1.0\n")
    with pytest.raises(CaseError, match="not both"):
        load_case(path)


def test_band_points_are_the_law_then_the_corners_of_its_region():
    assert band_points(1.0, 3.0, ((0.8, 1.2), (2.0, 4.0))) == \
        [(1.0, 3.0), (0.8, 2.0), (0.8, 4.0), (1.2, 2.0), (1.2, 4.0)]
    assert band_points(1.0, 3.0, None) == [(1.0, 3.0)]


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("experiments")
    case = two_tests(tmp)
    out = tmp / "sweep"
    r = runner.invoke(app, ["sweep", str(case), "--out", str(out), "--json", *TINY, *GRID])
    return case, out, r


def test_the_sweep_runs_the_fitted_test_at_its_conditions(swept):
    case, out, r = swept
    assert r.exit_code == 0, r.output
    index = json.loads((out / "experiments.json").read_text())
    assert [(e["name"], e.get("dir")) for e in index["experiments"]] == [("A", "A"), ("B", None)]
    manifest = json.loads((out / "A" / "manifest.json").read_text())
    assert manifest["case_name"] == "ti6al4v-speeds-A"
    assert [p["status"] for p in manifest["points"]] == ["complete"] * 4
    assert manifest["experiment"]["Fc_N_per_mm"] == 150.0


def test_predict_runs_each_test_at_the_law_and_resumes(swept, tmp_path):
    case, out, _ = swept
    r = runner.invoke(app, ["fit", str(out), "--json"])
    assert r.exit_code == 0, r.output
    law = json.loads(r.stdout)
    assert law["experiments"] == ["A"] and (out / "fit.json").exists()
    # a law at a grid point: the prediction of the fitted test is that point's swept run
    law.update(mu0=0.8, q=5.0)
    (tmp_path / "law.json").write_text(json.dumps(law))
    args = ["predict", str(case), "--law", str(tmp_path / "law.json"), "--estimate", "spline",
            "--out", str(tmp_path / "p"), "--json", *TINY]
    r = runner.invoke(app, args)
    assert r.exit_code == 0, r.output
    body = json.loads(r.stdout)
    a, b = body["tests"]
    assert (a["name"], a["fitted"], b["name"], b["fitted"]) == ("A", True, "B", False)
    from sphcut_cli.identify.fit import fit_directory
    swept_point = next(p for p in fit_directory(out / "A")["points"]
                       if (p["mu0"], p["q"]) == (0.8, 5.0))
    assert (a["Fc"], a["Ft"]) == (swept_point["Fc"], swept_point["Ft"])
    assert a["dev_Fc"] == pytest.approx((a["Fc"] - 150.0) / 150.0)
    assert a["pull_Ft"] == pytest.approx((a["Ft"] - 60.0) / (5.0 ** 2 + a["Ft_sem"] ** 2) ** 0.5)
    # B at its own speed: the 199.9 m/min cut takes 318.5/199.9 times the steps of A's
    from sphcut_cli.results.h5 import read_result
    steps = [read_result(t["file"])[0]["planned_end_s"] / read_result(t["file"])[0]["dt_s"]
             for t in (a, b)]
    assert steps[1] / steps[0] == pytest.approx(318.5 / 199.9, rel=0.01)
    assert (tmp_path / "p" / "prediction.png").exists()
    runs = sorted((tmp_path / "p").glob("*/*.h5"))
    stamps = [f.stat().st_mtime_ns for f in runs]
    again = runner.invoke(app, args)
    assert again.exit_code == 0 and json.loads(again.stdout)["tests"] == body["tests"]
    assert [f.stat().st_mtime_ns for f in runs] == stamps and len(runs) == 2
