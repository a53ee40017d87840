"""scripts/gpu_check.py, the one-call GPU check, runs end to end on tiny sizes (CPU against CPU
here: agreement must then be exact) and writes its table as JSON."""
import json
import subprocess
import sys

import pytest

from tests.conftest import ROOT, child_env


def test_gpu_check_smoke_writes_the_table(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "gpu_check.py"), "--smoke",
                        "--engine", "cpu", "--seconds", "0.05", "--out", str(tmp_path)],
                       cwd=ROOT, env=child_env(), capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    rep = json.loads((tmp_path / "gpu_check.json").read_text())
    agree = rep["agreement"]
    assert agree["pass"] and agree["ten_step_max_rel_diff"] == 0.0
    assert agree["Fc_mean_abs_diff_rel"] == 0.0 and agree["max_position_diff_over_dx"] == 0.0
    rows = {(t["label"], t["precision"]): t for t in rep["throughput"]}
    assert len(rows) == 2 * 3 + 2   # and the batch with the symplectic Euler scheme
    se, pc = rows[("25xsmall-se", "float64")], rows[("25xsmall", "float64")]
    # its step is 1.3 / 0.6410447 of the predictor–corrector's (docs/method.md §6)
    assert pc["n_steps_per_case"] / se["n_steps_per_case"] == \
        pytest.approx(1.3 / 0.6410447, rel=2e-3)
    for precision in ("float64", "float32"):
        single, batch = rows[("small", precision)], rows[("25xsmall", precision)]
        assert batch["n_cases"] == 25 and batch["n_particles"] == 25 * single["n_particles"]
        assert all(t["particle_steps_per_s"] > 0 for t in rep["throughput"])
