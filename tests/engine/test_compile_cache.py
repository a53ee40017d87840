"""The loops' code kept on disk (engine.compile_cache): a second process loads every loop it
needs instead of compiling it and computes the same numbers bit for bit as a process that
compiled them, and one that finds the entries damaged compiles them again; any change to the
package's source, the physics build or the loop's name gives another key."""
import json
import os
import subprocess
import sys

from sphcut_cli.engine.compile_cache import cache_dir, entry_key, source_digest
from sphcut_cli.physics.build import PhysicsOptions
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
used = [eng.pair_sums] + [f for f in eng.loops.values() if f.signatures]
print(json.dumps(dict(T=[float(t) for t in st.s[T]], T0=[float(t) for t in T0],
                      hits=sum(sum(f.stats.cache_hits.values()) for f in used),
                      misses=sum(sum(f.stats.cache_misses.values()) for f in used))))
"""


def steps_in_a_new_process(where):
    env = dict(os.environ, SPHCUT_CACHE_DIR=str(where), NUMBA_NUM_THREADS="1")
    r = subprocess.run([sys.executable, "-c", STEPS], cwd=ROOT, env=env, capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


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
