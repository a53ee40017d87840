"""`sphcut bench` end to end on the tiny suite: bench.json holds speed, accuracy (with errors
against the exact answers) and the stability map, and the three charts are PNGs."""
import json
import math

import pytest
from typer.testing import CliRunner

from sphcut_cli.bench.metrics import pareto_front
from sphcut_cli.bench.speed import cpu_ticks, stolen_share
from sphcut_cli.cli import app

PNG = b"\x89PNG\r\n\x1a\n"


def test_pareto_front_by_hand():
    # (cost, error): b beats c; a is cheapest; d is dearer and worse than b
    pts = [(1.0, 0.5), (2.0, 0.1), (3.0, 0.2), (4.0, 0.15), (5.0, 0.05)]
    assert pareto_front(pts) == [0, 1, 4]


def test_the_share_of_cpu_time_stolen_by_the_host_by_hand():
    # /proc/stat's first line: user nice system idle iowait irq softirq steal (guest ...)
    before = cpu_ticks("cpu  100 0 50 800 0 0 0 50 0 0")
    after = cpu_ticks("cpu  160 0 60 820 0 0 0 110 0 0")
    assert before == (1000, 50) and after == (1150, 110)
    assert stolen_share(before, after) == pytest.approx(60 / 150)
    assert cpu_ticks("intr 1 2 3") is None and stolen_share(None, after) is None


def test_tiny_bench_writes_json_and_charts(tmp_path):
    r = CliRunner().invoke(app, ["bench", "--suite", "tiny", "--out", str(tmp_path),
                                 "--no-peer"])
    assert r.exit_code == 0, r.output
    body = json.loads((tmp_path / "bench.json").read_text())
    assert body["suite"] == "tiny" and body["command"].startswith("sphcut bench")
    (speed,) = body["speed"]
    assert speed["n_particles"] == 13 * (round(2.0 / 0.025) + 1)    # the lattice, by hand
    assert speed["particle_steps_per_s"] > 0 and speed["wall_s_per_mm"] > 0
    assert speed["cpu_stolen_share"] is None or 0.0 <= speed["cpu_stolen_share"] <= 1.0
    acc = {a["label"]: a for a in body["accuracy"]}
    assert all(a["status"] == "complete" for a in acc.values())
    assert 0.0 < acc["plate n=6"]["error"] < 0.5          # coarse plate: softer, same order
    assert 0.0 < acc["heat dx=20um"]["error"] < 0.3
    assert acc["cut rows=17 (reference)"]["error"] == 0.0
    assert math.isfinite(acc["cut rows=13 mass x10"]["error"])
    # the forces against dx: two spacings, no extrapolation
    conv = body["convergence"]
    assert conv["measured"]["Fc"] == 157.5 and conv["measured"]["Ft_uncertainty"] == 5.1
    assert conv["norms"]["correct"]["rows"] == [17, 13]
    assert conv["norms"]["correct"]["dx_m"][0] == pytest.approx(0.3e-3 / 16)
    assert "reference_solver" not in conv["norms"]      # the tiny suite runs the default only
    assert "extrapolated" not in conv["norms"]["correct"]["Fc"]
    assert any(a.get("pareto") for a in body["accuracy"])
    stab = {s["label"]: s for s in body["stability"]}
    assert stab["plate default"]["status"] == "complete"
    # CFL 0.8 on h = 1.3 dx is dt > dx/c: the health checks stop it, it gives no numbers
    assert stab["plate cfl=1.0"]["status"] == "failed"
    assert stab["plate cfl=1.0"]["reason"].startswith("energy_growth")
    for name in ("bench-speed.png", "bench-accuracy.png", "bench-stability.png",
                 "bench-forces.png"):
        assert (tmp_path / name).read_bytes()[:8] == PNG
