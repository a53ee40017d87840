"""Hand a sweep to Slurm: a job array with one task per shard, then the fit as a job that depends
on the whole array. Writes the scripts; submits them only when asked. No numerics here.

The array runs the resolved case (DIR/slurm/case.toml, every --set applied), so the tasks and the
fit see exactly the case the user checked; each task is `sphcut sweep … --shard K/N`, which skips
what is done and resumes from checkpoints, so a requeued or re-submitted array loses nothing.
"""
import os
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from .case.load import case_to_toml


class SlurmError(Exception):
    """A Slurm step that failed: one line."""


@dataclass
class SlurmJob:
    sweep_script: Path
    fit_script: Path
    shards: int
    sweep_job: str = None
    fit_job: str = None


def _header(name, out_dir, partition, time_limit, gpus_per_task, extra):
    lines = ["#!/bin/bash", f"#SBATCH --job-name={name}",
             f"#SBATCH --output={out_dir / 'slurm' / (name + '-%A_%a.log')}"]
    if partition:
        lines.append(f"#SBATCH --partition={partition}")
    if time_limit:
        lines.append(f"#SBATCH --time={time_limit}")
    if gpus_per_task:
        lines.append(f"#SBATCH --gpus-per-task={gpus_per_task}")
    lines += [f"#SBATCH {e}" for e in extra]
    return lines


def write_scripts(case, out_dir, shards, partition=None, time_limit=None, gpus_per_task=0,
                  python=None, extra=()):
    """DIR/slurm/{case.toml, sweep.sbatch, fit.sbatch}; returns a SlurmJob (not submitted)."""
    out_dir = Path(out_dir).resolve()
    slurm_dir = out_dir / "slurm"
    slurm_dir.mkdir(parents=True, exist_ok=True)
    case_file = slurm_dir / "case.toml"
    case_file.write_text(case_to_toml(case))
    sphcut = f"{shlex.quote(python or sys.executable)} -m sphcut_cli"
    q = shlex.quote
    sweep = _header(f"{case.name}-sweep", out_dir, partition, time_limit, gpus_per_task, extra)
    sweep += [f"#SBATCH --array=1-{shards}", "set -euo pipefail",
              f"export NUMBA_CACHE_DIR=${{NUMBA_CACHE_DIR:-{q(str(slurm_dir / 'numba-cache'))}}}",
              # as many threads as CPUs the task was given (one, unless --cpus-per-task): more
              # would contend for them, and numba's parallel loops then wait on each other
              "export NUMBA_NUM_THREADS=${NUMBA_NUM_THREADS:-${SLURM_CPUS_PER_TASK:-1}}",
              f"{sphcut} sweep {q(str(case_file))} --out {q(str(out_dir))} "
              f"--shard \"$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT\""]
    fit = _header(f"{case.name}-fit", out_dir, partition, time_limit, 0, extra)
    fit[2] = fit[2].replace("%A_%a", "%j")
    fit += ["set -euo pipefail", f"{sphcut} fit {q(str(out_dir))}"]
    job = SlurmJob(slurm_dir / "sweep.sbatch", slurm_dir / "fit.sbatch", shards)
    for path, lines in ((job.sweep_script, sweep), (job.fit_script, fit)):
        path.write_text("\n".join(lines) + "\n")
        os.chmod(path, 0o755)
    return job


def _sbatch(args, env=None):
    try:
        r = subprocess.run(["sbatch", "--parsable", *args], capture_output=True, text=True,
                           timeout=120, env=env)
    except FileNotFoundError:
        raise SlurmError("sbatch: not found on PATH (is Slurm installed here?)") from None
    if r.returncode != 0:
        msg = (r.stderr or r.stdout).strip().splitlines()
        raise SlurmError(f"sbatch {' '.join(args)}: {msg[-1] if msg else f'exit {r.returncode}'}")
    m = re.match(r"\s*(\d+)", r.stdout)
    if not m:
        raise SlurmError(f"sbatch printed no job id: {r.stdout.strip()!r}")
    return m.group(1)


def submit(job, env=None):
    """Submit the array, then the fit after every task of it has ended (whatever its status:
    the fit names and excludes the failed points)."""
    job.sweep_job = _sbatch([str(job.sweep_script)], env)
    job.fit_job = _sbatch([f"--dependency=afterany:{job.sweep_job}", str(job.fit_script)], env)
    return job
