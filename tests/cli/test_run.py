"""`sphcut run`: --json shape, exit codes, and the result-file contract (README, "Result files")."""
import json

import h5py
import numpy as np
from typer.testing import CliRunner

from sphcut_cli.cli import app
from sphcut_cli.results.h5 import write_result
from tests.conftest import CASES

runner = CliRunner()
HEAT = str(CASES / "validation" / "heat_contact.toml")


def test_run_writes_a_complete_result_file_with_units(tmp_path):
    r = runner.invoke(app, ["run", HEAT, "--out", str(tmp_path), "--json",
                            "--set", "heat.end_time_s=1e-4", "--set", "output.history_rows=5"])
    assert r.exit_code == 0, r.output
    body = json.loads(r.stdout)
    assert body["status"] == "complete" and body["n_steps"] > 0
    with h5py.File(body["path"]) as f:
        for key in ("sphcut_version", "case_toml", "case_hash", "engine", "precision", "status",
                    "failure_reason", "n_particles", "n_steps", "dt_s", "wall_time_s",
                    "particle_steps_per_s"):
            assert key in f.attrs, key
        assert f.attrs["status"] == "complete"
        assert 'scene = "heat_contact"' in f.attrs["case_toml"]
        assert len(f["history/time"]) == 5
        for ds in list(f["history"].values()) + list(f["fields/0"].values()):
            assert "units" in ds.attrs, ds.name
        assert f["history/time"][-1] == np.float64(body["n_steps"] * body["dt_s"])


def test_failed_simulation_exits_1_with_the_reason(tmp_path):
    r = runner.invoke(app, ["run", str(CASES / "validation" / "rings.toml"), "--out",
                            str(tmp_path), "--json", "--set", "rings.spacing_m=2e-3",
                            "--set", "numerics.cfl=3.0", "--set", "rings.end_time_s=5e-5"])
    assert r.exit_code == 1, r.output
    body = json.loads(r.stdout)
    assert body["status"] == "failed" and body["failure_reason"]


def test_result_is_written_atomically(tmp_path, monkeypatch):
    """A writer that dies midway leaves no file under the final name."""
    target = tmp_path / "x.h5"

    class Boom(Exception):
        pass

    def bad_history():
        yield "time", [0.0]
        raise Boom

    class History(dict):
        def items(self):
            return bad_history()
    try:
        write_result(target, {"status": "complete"}, History(), {"time": "s"}, [])
    except Boom:
        pass
    assert not target.exists() and not list(tmp_path.iterdir())
