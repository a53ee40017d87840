"""`sphcut sweep` and `sphcut fit` on a tiny cut: one file per grid point, resume, shards, and a
batched point identical to the same point run alone (cases in a batch never see each other)."""
import json
import re

import numpy as np
import pytest
from typer.testing import CliRunner

from sphcut_cli.case.load import load_case
from sphcut_cli.cli import app
from sphcut_cli.results.h5 import read_result
from sphcut_cli.sweep import grid_points, parse_shard, shard_points, SweepError
from tests.conftest import CASES

runner = CliRunner()
QUICK = str(CASES / "ti6al4v-quick.toml")
TINY = ["--set", "workpiece.length_mm=0.7", "--set", "cut.length_mm=0.05",
        "--set", "output.history_rows=20", "--set", "output.snapshots=1",
        "--set", "sweep.mu0=[0.2, 0.8]", "--set", "sweep.q=[1.0, 5.0]"]


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep")
    # two batches of two points
    r = runner.invoke(app, ["sweep", QUICK, "--out", str(out), "--json", "--batch", "2", *TINY])
    return out, r


def test_sweep_writes_one_complete_file_per_grid_point(swept):
    out, r = swept
    assert r.exit_code == 0, r.output
    body = json.loads(r.stdout)
    assert len(body["run"]) == 4 and body["failed"] == []
    manifest = json.loads((out / "manifest.json").read_text())
    assert [p["status"] for p in manifest["points"]] == ["complete"] * 4
    seen = set()
    for p in manifest["points"]:
        attrs, hist, _ = read_result(out / p["file"])
        seen.add((attrs["mu0"], attrs["q"]))
        assert hist["Fc"][-1] > 0
    assert seen == {(0.2, 1.0), (0.2, 5.0), (0.8, 1.0), (0.8, 5.0)}


def test_a_sweep_tells_what_its_other_points_would_take(swept):
    # after the first batch, the other two points at the first two's pace take as long as they
    # did; after the last, nothing is left to tell
    _, r = swept
    lines = [line for line in r.stderr.splitlines() if "at this pace" in line]
    assert len(lines) == 1, r.stderr
    m = re.fullmatch(r"  2 of 4 point\(s\) run in (\d+ s|[\d.]+ min); the other 2 at this "
                     r"pace: about (\d+ s|[\d.]+ min) more", lines[0])
    assert m and m.group(1) == m.group(2), lines[0]


def test_sweep_resumes_without_rerunning_complete_points(swept):
    out, _ = swept
    files = sorted(out.glob("*.h5"))
    stamps = [f.stat().st_mtime_ns for f in files]
    r = runner.invoke(app, ["sweep", QUICK, "--out", str(out), "--json", *TINY])
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout) == {"out": str(out), "run": [], "skipped": 4, "elsewhere": [],
                                    "failed": []}
    assert [f.stat().st_mtime_ns for f in files] == stamps


def test_a_corrected_measurement_keeps_the_simulated_points(swept):
    # [experiment] does not change what a run computes: the sweep skips every point, and the fit
    # of the same files uses the new forces
    out, _ = swept
    files = sorted(out.glob("*.h5"))
    stamps = [f.stat().st_mtime_ns for f in files]
    edit = ["--set", "experiment.Fc_N_per_mm=150.0",
            "--set", "experiment.Ft_uncertainty_N_per_mm=3.0"]
    r = runner.invoke(app, ["sweep", QUICK, "--out", str(out), "--json", *TINY, *edit])
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["skipped"] == 4
    assert [f.stat().st_mtime_ns for f in files] == stamps
    r = runner.invoke(app, ["fit", str(out), "--json"])
    body = json.loads(r.stdout)
    assert body["experiment"]["Fc_N_per_mm"] == 150.0
    assert body["experiment"]["Ft_uncertainty_N_per_mm"] == 3.0
    runner.invoke(app, ["sweep", QUICK, "--out", str(out), "--json", *TINY])   # as it was


def test_batched_point_equals_the_same_point_run_alone(swept, tmp_path):
    out, _ = swept
    r = runner.invoke(app, ["run", QUICK, "--out", str(tmp_path), "--json", *TINY,
                            "--set", "friction.mu0=0.8", "--set", "friction.q=1.0"])
    assert r.exit_code == 0, r.output
    _, alone, _ = read_result(json.loads(r.stdout)["path"])
    (batched,) = [f for f in out.glob("*_002_*.h5")]
    _, inbatch, _ = read_result(batched)
    for name in ("Fc", "Ft", "plastic_work", "heat"):
        np.testing.assert_array_equal(alone[name], inbatch[name])


def test_fit_of_the_sweep_writes_fit_json_and_plot(swept):
    out, _ = swept
    r = runner.invoke(app, ["fit", str(out), "--json"])
    assert r.exit_code == 0, r.output
    body = json.loads(r.stdout)
    assert 0.2 <= body["mu0"] <= 0.8 and 1.0 <= body["q"] <= 5.0
    assert (out / "fit.json").exists() and all((out / f).read_bytes()[:4] == b"\x89PNG"
                                          for f in ("fit-surface.png", "fit-forces.png"))


def test_shards_split_the_grid_disjointly_and_completely():
    case = load_case(CASES / "ti6al4v.toml")
    points = grid_points(case)
    assert len(points) == 25
    shards = [shard_points(points, k, 4) for k in range(1, 5)]
    indices = sorted(p.index for s in shards for p in s)
    assert indices == list(range(25))
    assert max(map(len, shards)) - min(map(len, shards)) <= 1


@pytest.mark.parametrize("text", ["0/3", "4/3", "a/b", "2", "1/0"])
def test_bad_shard_is_a_one_line_error(text):
    with pytest.raises(SweepError):
        parse_shard(text)
    r = runner.invoke(app, ["sweep", QUICK, "--shard", text])
    assert r.exit_code == 2
    assert "--shard" in r.stderr and "Traceback" not in r.output


def test_fit_of_a_directory_without_a_sweep_exits_2(tmp_path):
    r = runner.invoke(app, ["fit", str(tmp_path)])
    assert r.exit_code == 2 and "not a sweep directory" in r.stderr


def test_fit_verify_resimulates_at_the_optimum(swept):
    out, _ = swept
    r = runner.invoke(app, ["fit", str(out), "--verify", "--json"])
    assert r.exit_code == 0, r.output
    body = json.loads(r.stdout)
    v = body["verify"]
    assert v["status"] == "complete"
    attrs, _, _ = read_result(v["file"])
    assert (attrs["mu0"], attrs["q"]) == pytest.approx((body["mu0"], body["q"]))
    exp = body["experiment"]
    assert v["err_Fc"] == pytest.approx(abs(exp["Fc_N_per_mm"] - v["Fc"]) / exp["Fc_N_per_mm"])


@pytest.mark.parametrize("env, expected", [
    ({}, (1, 1)),
    ({"SLURM_ARRAY_TASK_ID": "0", "SLURM_ARRAY_TASK_COUNT": "5"}, (1, 5)),
    ({"SLURM_ARRAY_TASK_ID": "3", "SLURM_ARRAY_TASK_COUNT": "5", "SLURM_ARRAY_TASK_MIN": "1"},
     (3, 5)),
])
def test_shard_defaults_to_the_slurm_array_task(env, expected):
    assert parse_shard(None, env) == expected


def test_a_strided_slurm_array_needs_an_explicit_shard():
    with pytest.raises(SweepError, match="--shard"):
        parse_shard(None, {"SLURM_ARRAY_TASK_ID": "2", "SLURM_ARRAY_TASK_COUNT": "3",
                           "SLURM_ARRAY_TASK_STEP": "2"})
