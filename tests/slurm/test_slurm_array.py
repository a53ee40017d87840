"""Sweeps on a real Slurm: a one-node slurmctld + slurmd (and munge) started by the
fixture from tests/slurm/slurm.conf.in, the quick sweep submitted as a job array with the fit as
a dependent job; the fit must equal a local run's. Skipped, saying why, where Slurm is missing."""
import json
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from sphcut_cli.case.load import load_case
from sphcut_cli.identify.fit import fit_directory
from sphcut_cli.results.h5 import read_result
from sphcut_cli.sweep import run_sweep
from tests.conftest import CASES, ROOT

HERE = Path(__file__).parent
QUICK = CASES / "ti6al4v-quick.toml"
SETS = ["workpiece.length_mm=0.7", "cut.length_mm=0.05", "output.history_rows=20",
        "output.snapshots=1", "sweep.mu0=[0.2, 0.8]", "sweep.q=[1.0, 5.0]"]
DAEMONS = ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo", "scancel")


def _missing():
    gone = [d for d in DAEMONS if shutil.which(d) is None and not Path(f"/usr/sbin/{d}").exists()]
    if gone:
        return f"Slurm is not installed here (missing {', '.join(gone)}; " \
               f"apt-get install slurm-wlm munge, as .ci/run does)"
    if os.geteuid() != 0:
        return "the test cluster's daemons need root (SlurmUser=root)"
    return None


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait(what, check, timeout):
    deadline = time.monotonic() + timeout
    while not check():
        if time.monotonic() > deadline:
            raise TimeoutError(what)
        time.sleep(0.5)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    reason = _missing()
    if reason:
        pytest.skip(reason)
    d = tmp_path_factory.mktemp("slurm")
    for sub in ("state", "spool"):
        (d / sub).mkdir()
    key = d / "munge.key"
    key.write_bytes(os.urandom(1024))
    key.chmod(0o400)
    sock = d / "munge.sock"
    host = socket.gethostname().split(".")[0]
    conf = (HERE / "slurm.conf.in").read_text()
    mem_mb = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") // 2**20 // 2
    for k, v in dict(HOST=host, CTLD_PORT=_free_port(), SLURMD_PORT=_free_port(), DIR=d,
                     MUNGE_SOCKET=sock, CPUS=os.cpu_count(), MEMORY_MB=mem_mb).items():
        conf = conf.replace(f"@{k}@", str(v))
    (d / "slurm.conf").write_text(conf)
    env = dict(os.environ, SLURM_CONF=str(d / "slurm.conf"), PYTHONPATH=str(ROOT))
    sbin = lambda name: shutil.which(name) or f"/usr/sbin/{name}"  # noqa: E731
    procs = [subprocess.Popen([sbin("munged"), "-F", "--force", f"--key-file={key}",
                               f"--socket={sock}", f"--pid-file={d / 'munged.pid'}",
                               f"--log-file={d / 'munged.log'}", f"--seed-file={d / 'seed'}"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)]
    try:
        _wait("munged socket", sock.exists, 30)
        procs.append(subprocess.Popen([sbin("slurmctld"), "-D", "-i"], env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT))
        procs.append(subprocess.Popen([sbin("slurmd"), "-D", "-N", host], env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT))

        def idle():
            r = subprocess.run(["sinfo", "-h", "-o", "%T"], env=env, capture_output=True,
                               text=True)
            return r.returncode == 0 and "idle" in r.stdout
        try:
            _wait("node idle", idle, 90)
        except TimeoutError:
            logs = "".join((d / f).read_text()[-1500:] for f in ("slurmctld.log", "slurmd.log")
                           if (d / f).exists())
            pytest.fail(f"the test cluster did not come up:\n{logs}")
        yield env
    finally:
        subprocess.run(["scancel", "--user=root"], env=env, capture_output=True)
        for p in reversed(procs):
            p.terminate()
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                p.kill()


def test_sweep_array_and_dependent_fit_on_slurm_equal_a_local_run(cluster, tmp_path):
    # the local run first: its loops, compiled here, are then loaded by the jobs
    local = tmp_path / "local"
    run_sweep(load_case(QUICK, SETS), local, plots=False, checkpoint_every_s=None)
    out = tmp_path / "slurm-sweep"
    cmd = [sys.executable, "-m", "sphcut_cli", "sweep", str(QUICK), "--out", str(out),
           "--slurm", "--shards", "2", "--submit", "--json", "--time", "00:20:00"]
    for s in SETS:
        cmd += ["--set", s]
    env = {k: v for k, v in cluster.items() if k != "NUMBA_NUM_THREADS"}   # Slurm's to say
    r = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    job = json.loads(r.stdout)
    assert job["shards"] == 2 and job["sweep_job"] and job["fit_job"]

    def finished():
        q = subprocess.run(["squeue", "-h", "-j", f"{job['sweep_job']},{job['fit_job']}"],
                           env=cluster, capture_output=True, text=True)
        return q.returncode == 0 and not q.stdout.strip()
    _wait("the array and the fit to finish", finished, 900)
    logs = sorted((out / "slurm").glob("*.log"))
    assert len(logs) == 3, [p.name for p in logs]          # two array tasks and the fit
    for task in (p for p in logs if "-sweep-" in p.name):   # on the one CPU Slurm gave it
        assert "(1 CPU thread(s))" in task.read_text(), task.read_text()[-800:]
    assert (out / "fit.json").exists(), "\n".join(p.read_text()[-800:] for p in logs)

    on_slurm, here = json.loads((out / "fit.json").read_text()), fit_directory(local)
    for key in ("mu0", "q", "err_F", "err_Fc", "err_Ft"):
        assert on_slurm[key] == pytest.approx(here[key], rel=1e-12, abs=1e-12), key
    for f in sorted(local.glob("*.h5")):
        a, b = read_result(f)[1], read_result(out / f.name)[1]
        assert np.array_equal(a["Fc"], b["Fc"]) and np.array_equal(a["Ft"], b["Ft"]), f.name
