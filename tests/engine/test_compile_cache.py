"""The loops' code kept on disk (engine.compile_cache): a second process loads every loop it
needs instead of compiling it and computes the same numbers bit for bit as a process that
compiled them, and one that finds the entries damaged compiles them again; any change to the
package's source, the physics build or the loop's name gives another key."""
import json
import math
import os
import subprocess
import sys

from sphcut_cli.engine.compile_cache import cache_dir, entry_key, source_digest
from sphcut_cli.physics.build import PhysicsOptions
from tests import naive
from tests.engine.test_artificial_stress import S1
from tests.conftest import ROOT

# a heat-only cloud stepped a few times: the schedule's generated loops, the pair loop's
# closure and the parallel loops all go through the cache
STEPS = """
import json, sys
import numpy as np
from sphcut_cli.engine.cpu import CpuEngine
from sphcut_cli.physics.build import PhysicsOptions
from sphcut_cli.physics.layout import T, X
from tests.engine.test_neighbour_lists import cloud
st = cloud(3, n=400, cases=1)
st.s[T] = 300.0 + 50.0 * st.s[X]
T0 = st.s[T].copy()
eng = CpuEngine(PhysicsOptions(mechanics=False, plasticity=False, artificial_stress=False))
eng.prepare(st)
for k in range(5):
    eng.step(st, 1e-3, k * 1e-3)
used = list(eng.pair_sums.values()) + [f for f in eng.loops.values() if f.signatures]
print(json.dumps(dict(T=[float(t) for t in st.s[T]], T0=[float(t) for t in T0],
                      hits=sum(sum(f.stats.cache_hits.values()) for f in used),
                      misses=sum(sum(f.stats.cache_misses.values()) for f in used))))
"""


# the tension block of test_artificial_stress, its rates on each build named (a build with
# mechanics or one of heat alone: the same loops and pair walk, other code); first a small
# function ("pad": one more), whose symbol name every process would give alike if it counted
# from 1
BUILDS = """
import json, sys
from numba import njit
from sphcut_cli.physics.build import PhysicsOptions
from sphcut_cli.physics.layout import DVX
from tests.engine.test_artificial_stress import tension_block
from tests.engine.test_cpu_vs_naive import cpu_rates
first = njit(lambda x: x + 1.0)
first(1.0)
out = dict(name=next(iter(first.overloads.values())).fndesc.mangled_name)
for build in sys.argv[1:]:
    if build == "pad":
        njit(lambda x: x + 2.0)(1.0)
        continue
    st = cpu_rates(tension_block(0.0), PhysicsOptions(
        mechanics=build == "mechanics", conduction=False, plasticity=False,
        artificial_stress=True, gradient_correction=False))
    out[build] = [float(a) for a in st.d[DVX]]
print(json.dumps(out))
"""


def in_a_new_process(script, where, *args):
    env = dict(os.environ, SPHCUT_CACHE_DIR=str(where), NUMBA_NUM_THREADS="1")
    r = subprocess.run([sys.executable, "-c", script, *args], cwd=ROOT, env=env,
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


def steps_in_a_new_process(where):
    return in_a_new_process(STEPS, where)


def test_a_second_process_loads_the_loops_and_computes_the_same_numbers(tmp_path):
    first = steps_in_a_new_process(tmp_path / "cache")
    second = steps_in_a_new_process(tmp_path / "cache")
    uncached = steps_in_a_new_process("off")
    assert first["hits"] == 0 and first["misses"] >= 5   # every loop compiled once
    assert second["misses"] == 0 and second["hits"] == first["misses"]
    assert uncached["hits"] == 0   # compiled again
    assert second["T"] == first["T"] == uncached["T"]
    # entries cut short (a full disk, a killed process) are compiled again, the same numbers
    for entry in (tmp_path / "cache").glob("*.nbc"):
        entry.write_bytes(entry.read_bytes()[:100])
    damaged = steps_in_a_new_process(tmp_path / "cache")
    assert damaged["hits"] == 0 and damaged["T"] == first["T"]
    # conduction ran, and conserved the heat (equal masses and heat capacities: Σ T)
    assert max(abs(a - b) for a, b in zip(first["T"], first["T0"])) > 1e-3
    assert abs(sum(first["T"]) - sum(first["T0"])) < 1e-10 * sum(first["T0"])


def test_a_loop_loaded_from_the_cache_runs_its_own_code_beside_another_builds(tmp_path):
    # one process compiles the mechanical build; a second compiles the heat-only build first,
    # whose pair walk has the same qualified name and types, then loads the mechanical one: its
    # walk must not call the heat-only walk (which sums no forces). Counting from 1, the pad
    # gives the heat-only walk the count the mechanical one had in the first process, and so
    # its very name.
    first = in_a_new_process(BUILDS, tmp_path, "mechanics")
    second = in_a_new_process(BUILDS, tmp_path, "pad", "heat", "mechanics")
    assert first["name"] != second["name"]   # numba would count from 1 in both
    assert max(map(abs, second["heat"])) == 0.0
    assert second["mechanics"] == first["mechanics"]
    # dv/dt = (S1/ρ) Σ_lattice i² (−W'/r) [dx units] at every particle inside the block: the
    # stress's gradient on the kernel gradient, by hand
    lattice = sum(i * i * -naive.kernel(math.hypot(i, j), 1.3)[1] / math.hypot(i, j)
                  for i in range(-3, 4) for j in range(-3, 4) if (i, j) != (0, 0))
    inside = [a for a in first["mechanics"] if abs(a - S1 / 1000.0 * lattice) < 1e-9 * S1 / 1000.0]
    assert len(inside) >= 144   # the 12 × 12 inner particles of test_artificial_stress


def test_any_change_of_source_build_or_name_gives_another_key(tmp_path):
    (tmp_path / "physics").mkdir()
    (tmp_path / "physics" / "kernel.py").write_text("C = 1\n")
    (tmp_path / "engine.py").write_text("def loop(): pass\n")
    digest = source_digest(tmp_path)
    assert source_digest(tmp_path) == digest   # a digest of the files, nothing else
    (tmp_path / "physics" / "kernel.py").write_text("C = 2\n")   # a callee's file edited
    edited = source_digest(tmp_path)
    (tmp_path / "physics" / "extra.py").write_text("")           # a file added
    added = source_digest(tmp_path)
    assert len({digest, edited, added}) == 3
    plain, corrected = PhysicsOptions(), PhysicsOptions(gradient_correction=True)
    keys = {entry_key("cpu.predict", plain, digest), entry_key("cpu.predict", plain, edited),
            entry_key("cpu.predict", corrected, digest), entry_key("cpu.correct", plain, digest)}
    assert len(keys) == 4
    assert entry_key("cpu.predict", plain, digest) == entry_key("cpu.predict", PhysicsOptions(),
                                                                digest)


def test_the_cache_is_off_or_where_it_is_told(monkeypatch, tmp_path):
    for off in ("off", "0", "no", ""):
        monkeypatch.setenv("SPHCUT_CACHE_DIR", off)
        assert cache_dir() is None
    monkeypatch.setenv("SPHCUT_CACHE_DIR", str(tmp_path))
    assert cache_dir() == str(tmp_path)
