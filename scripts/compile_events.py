"""Where a test run's compilation goes: numba's compile events, with the test that caused each.

As a pytest plugin (each xdist worker writes its own file into $COMPILE_EVENTS_DIR):

    COMPILE_EVENTS_DIR=/tmp/ce PYTHONPATH=scripts make test PYTEST_ADDOPTS="-p compile_events"

then `python scripts/compile_events.py /tmp/ce` sums the seconds by test file and by function.
Only the outermost compilation of a nest is counted (a loop's, not its inlined bodies' again);
child processes (the CLI's, the scripts') are not seen.
"""
import collections
import json
import os
import sys
import time
from pathlib import Path

_now = {"test": "<collection>", "starts": []}


def pytest_configure(config):
    from numba.core import event

    where = Path(os.environ.get("COMPILE_EVENTS_DIR", "compile-events"))
    where.mkdir(parents=True, exist_ok=True)
    out = open(where / f"{os.environ.get('PYTEST_XDIST_WORKER', 'main')}.jsonl", "a")

    class Listener(event.Listener):
        def on_start(self, ev):
            _now["starts"].append(time.perf_counter())

        def on_end(self, ev):
            t0 = _now["starts"].pop()
            if not _now["starts"]:
                fn = getattr(ev.data.get("dispatcher"), "py_func", None)
                out.write(json.dumps(dict(test=_now["test"], s=time.perf_counter() - t0,
                                          fn=getattr(fn, "__qualname__", "?"))) + "\n")
                out.flush()

    event.register("numba:compile", Listener())


def pytest_runtest_setup(item):
    _now["test"] = item.nodeid


def summary(where):
    rows = [json.loads(line) for f in sorted(Path(where).glob("*.jsonl")) for line in open(f)]
    print(f"{len(rows)} compilations, {sum(r['s'] for r in rows):.0f} s")
    for key in ("file", "fn"):
        total, count = collections.defaultdict(float), collections.Counter()
        for r in rows:
            k = r["test"].split("::")[0] if key == "file" else r["fn"]
            total[k] += r["s"]
            count[k] += 1
        print()
        for k, s in sorted(total.items(), key=lambda kv: -kv[1])[:20]:
            print(f"{s:7.1f} s {count[k]:4d}  {k}")


if __name__ == "__main__":
    summary(sys.argv[1] if len(sys.argv) > 1 else "compile-events")
