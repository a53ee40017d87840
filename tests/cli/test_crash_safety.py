"""Nothing a user computed is lost: a quick sweep killed with SIGKILL at three random
moments and resumed each time ends with every result complete and identical, bit for bit, to an
uninterrupted sweep's; two sweeps on one directory never run the same point."""
import os
import random
import signal
import subprocess
import sys
import time

import numpy as np

from sphcut_cli.case.load import load_case
from sphcut_cli.results.h5 import read_result
from sphcut_cli.sweep import point_locks, grid_points, run_sweep
from tests.conftest import CASES, ROOT, child_env

QUICK = CASES / "ti6al4v-quick.toml"
SETS = ["workpiece.length_mm=0.7", "cut.length_mm=0.1", "output.history_rows=40",
        "output.snapshots=2", "sweep.mu0=[0.3, 0.9]", "sweep.q=[2.0]"]


def _sweep_command(out):
    cmd = [sys.executable, "-m", "sphcut_cli", "sweep", str(QUICK), "--out", str(out),
           "--batch", "1", "--checkpoint-every", "0.5"]
    for s in SETS:
        cmd += ["--set", s]
    return cmd


def _progress_marks(out):
    """What has been saved so far: result files and checkpoint versions."""
    return {(p.name, p.stat().st_mtime_ns) for p in out.glob("*.h5")} | \
           {(p.name, p.stat().st_mtime_ns) for p in out.glob(".*.ckpt-*.npz")}


def _assert_whole(out):
    for p in out.glob("*.h5"):
        attrs, _, _ = read_result(p)      # a partial file would not open
        assert attrs["status"] == "complete", p


def _same(a, b):
    (attrs_a, hist_a, snaps_a), (attrs_b, hist_b, snaps_b) = read_result(a), read_result(b)
    assert attrs_a["status"] == attrs_b["status"] == "complete"
    assert sorted(hist_a) == sorted(hist_b)
    for k in hist_a:
        assert np.array_equal(hist_a[k], hist_b[k]), k
    assert [t for t, _ in snaps_a] == [t for t, _ in snaps_b]
    for (_, fa), (_, fb) in zip(snaps_a, snaps_b):
        for k in fa:
            assert np.array_equal(fa[k], fb[k]), k


def test_sweep_killed_twice_resumes_to_the_uninterrupted_result(tmp_path):
    case = load_case(QUICK, SETS)
    reference = tmp_path / "reference"
    run_sweep(case, reference, batch=1, plots=False, checkpoint_every_s=None)
    killed = tmp_path / "killed"
    killed.mkdir()
    rng = random.Random(20261214)
    env = child_env(PYTHONPATH=str(ROOT))
    kills = 0
    for _ in range(2):
        before = _progress_marks(killed)
        proc = subprocess.Popen(_sweep_command(killed), cwd=ROOT, env=env,
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        deadline = time.monotonic() + 300
        while _progress_marks(killed) <= before and proc.poll() is None:
            assert time.monotonic() < deadline, "the sweep saved nothing in 300 s"
            time.sleep(0.05)
        time.sleep(rng.uniform(0.0, 1.5))       # a random moment after it has saved something
        if proc.poll() is None:
            proc.send_signal(signal.SIGKILL)
            kills += 1
        proc.wait()
        _assert_whole(killed)
    assert kills == 2
    final = subprocess.run(_sweep_command(killed), cwd=ROOT, env=env, capture_output=True,
                           text=True, timeout=600)
    assert final.returncode == 0, final.stderr[-2000:]
    names = sorted(p.name for p in reference.glob("*.h5"))
    assert len(names) == 2 and names == sorted(p.name for p in killed.glob("*.h5"))
    for name in names:
        _same(reference / name, killed / name)
    # the first point's run was killed after its first checkpoint: it went on from there
    assert read_result(killed / names[0])[0]["resumed_at_step"] > 0
    assert not list(killed.glob(".*.ckpt-*")) and not list(killed.glob(".*.tmp"))


def test_a_point_locked_by_another_sweep_is_left_alone(tmp_path):
    case = load_case(QUICK, SETS + ["cut.length_mm=0.02"])
    first, second = grid_points(case)
    with point_locks(tmp_path, case, [first]) as (held, busy):
        assert held == [first] and not busy
        results, done, elsewhere = run_sweep(case, tmp_path, plots=False,
                                             checkpoint_every_s=None)
    assert [r.params["mu0"] for r in results] == [second.mu0]
    assert list(elsewhere) == [first.index] and f"pid {os.getpid()}" in elsewhere[first.index]
    results, done, elsewhere = run_sweep(case, tmp_path, plots=False, checkpoint_every_s=None)
    assert [r.params["mu0"] for r in results] == [first.mu0] and not elsewhere


def test_a_sweep_too_big_for_memory_is_split_into_batches(tmp_path, monkeypatch):
    import sphcut_cli.case.models as models
    case = load_case(QUICK, SETS + ["cut.length_mm=0.02"])
    one_point = case.particles() * models.BYTES_PER_PARTICLE
    monkeypatch.setattr(models, "machine_memory_bytes", lambda: int(2.5 * one_point))
    batches = []
    run_sweep(case, tmp_path, plots=False, checkpoint_every_s=None,
              on_batch=lambda results: batches.append(len(results)))
    assert batches == [1, 1]     # half of 2.5 points' memory holds one point
