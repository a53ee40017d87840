"""Checkpoints of a running batch, so that a killed run resumes where it was.

One .npz file (no pickle) per batch: the engine state arrays in their current order, the step,
the stepper's energy baseline and case statuses, and what the job has gathered so far (history
rows and snapshots), as JSON beside the arrays. Written under a temporary name and renamed, at a
wall-clock interval; removed once the result files are written. Neighbour lists are rebuilt by
the first step's sort; the contact history lives in the state (cont), so nothing derived is lost.
"""
import hashlib
import json
import os
import time
from pathlib import Path

import numpy as np

from .atomic import temporary_name

STATE_ARRAYS = ("s", "s0", "d", "aux", "cont", "iv")
FORMAT = 1


def checkpoint_path(out_dir, case_hash, names):
    """The checkpoint file of one batch: keyed by the case and the result names it will write."""
    key = hashlib.sha256(json.dumps([case_hash, list(names)]).encode()).hexdigest()[:16]
    return Path(out_dir) / f".{names[0]}.ckpt-{key}.npz", key


class Checkpointer:
    """Saves every `every_s` seconds of wall time; `payload` is the job's own data: a pair of
    callables (dump() → (json-able dict, {name: array}), load(dict, arrays))."""

    def __init__(self, path, key, every_s, dump, load):
        self.path, self.key, self.every_s = Path(path), key, every_s
        self.dump, self.load = dump, load
        self.last = time.monotonic()
        self.saved = 0

    def due(self):
        return self.every_s is not None and time.monotonic() - self.last >= self.every_s

    def save(self, state, step, e0, cases, wall_s):
        meta, arrays = self.dump()
        body = {f"state/{k}": getattr(state, k) for k in STATE_ARRAYS}
        body.update({f"job/{k}": v for k, v in arrays.items()})
        body["e0"] = np.asarray(e0, dtype=np.float64)
        head = dict(format=FORMAT, key=self.key, step=int(step), wall_s=float(wall_s),
                    cases=cases, job=meta)
        body["meta"] = np.frombuffer(json.dumps(head).encode(), dtype=np.uint8)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        tmp = temporary_name(self.path)
        with open(tmp, "wb") as f:
            np.savez(f, **body)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, self.path)
        self.last = time.monotonic()
        self.saved += 1

    def resume(self, state):
        """Restore state and job data from the checkpoint, if there is one for this batch;
        returns (step, e0, cases, wall_s) or None. A checkpoint that does not fit is ignored."""
        if not self.path.exists():
            return None
        try:
            with np.load(self.path, allow_pickle=False) as z:
                head = json.loads(bytes(z["meta"]).decode())
                if head.get("format") != FORMAT or head.get("key") != self.key:
                    return None
                arrays = {k: z[f"state/{k}"] for k in STATE_ARRAYS}
                # the fields must match; the particles may be fewer (finished cases leave
                # the batch)
                if any(arrays[k].ndim != getattr(state, k).ndim
                       or arrays[k].shape[:-1] != getattr(state, k).shape[:-1]
                       or arrays[k].shape[-1] > getattr(state, k).shape[-1]
                       for k in STATE_ARRAYS):
                    return None
                job = {k[4:]: z[k] for k in z.files if k.startswith("job/")}
                e0 = z["e0"]
        except (OSError, ValueError, KeyError):
            return None   # a damaged checkpoint costs the time since the start, nothing else
        for k, v in arrays.items():
            setattr(state, k, np.ascontiguousarray(v))
        self.load(head["job"], job)
        return head["step"], e0, head["cases"], head["wall_s"]

    def remove(self):
        try:
            self.path.unlink()
        except FileNotFoundError:
            pass
