"""The CPU loops' machine code kept on disk between processes, keyed by all of sphcut's source.

The engine's loops are generated per physics build (engine.schedule writes their source; the
pair loop is a closure over the build's functions), which numba's own cache cannot key: it hashes
the file that defines a function, not the functions it calls, and a closure's captured
dispatchers differ from process to process. Here each loop's entry is keyed by a digest of every
source file of the package (so an edit anywhere, in the physics a loop inlines included,
compiles anew), the library versions, the physics build and the loop's name; numba checks the
CPU model and its features itself. A process that finds the entry loads the loop in about a
second instead of compiling it (some 25 s for a cut's loops, 30 s more with the pair blocks).

An entry that cannot be read or written is compiled, with a warning: the cache never fails a run.
Where: $SPHCUT_CACHE_DIR, else numba's $NUMBA_CACHE_DIR, else ~/.cache/sphcut;
SPHCUT_CACHE_DIR=off compiles every process, as numba does without a cache.

A loop loaded from the disk must not call code compiled in this process (process_unique_ids).
"""
import hashlib
import itertools
import os
import secrets
import sys
import warnings
from functools import lru_cache
from pathlib import Path

import llvmlite
import numba
import numpy as np
from numba.core.caching import (
    CompileResultCacheImpl, FunctionCache, IndexDataCacheFile, _CacheLocator,
)

PACKAGE = Path(__file__).resolve().parents[1]


def process_unique_ids():
    """Start numba's count of compiled functions at a random point in each process.

    A function's symbol is its qualified name, its argument types and that count (from 1 in
    every process), and the helpers a loop calls (the pair walk, a parallel loop's body) are
    linked as one-definition symbols: where a loop loaded from the cache, compiled by another
    process, holds a helper whose name a helper compiled here already has (another physics
    build's, same qualified name, same count), its calls go to the helper compiled here, with
    no error (github.com/numba/numba/issues/10486). Counts drawn from a 62-bit range do not meet.
    """
    from numba.core.bytecode import FunctionIdentity
    FunctionIdentity._unique_ids = itertools.count(1 + secrets.randbits(62))


def source_digest(root=PACKAGE):
    """sha256 of every .py file under root (names and contents, in name order), of the
    versions of Python, numba, llvmlite and numpy, and of numba's settings that change the
    code it makes (NUMBA_OPT, NUMBA_BOUNDSCHECK)."""
    h = hashlib.sha256()
    for path in sorted(Path(root).rglob("*.py")):
        h.update(str(path.relative_to(root)).encode())
        h.update(b"\0")
        h.update(path.read_bytes())
        h.update(b"\0")
    for version in (sys.version, numba.__version__, llvmlite.__version__, np.__version__,
                    str(numba.config.OPT), str(numba.config.BOUNDSCHECK)):
        h.update(version.encode())
    return h.hexdigest()


@lru_cache(maxsize=1)
def package_digest():
    return source_digest(PACKAGE)


def cache_dir():
    """The cache's folder, or None where caching is off."""
    where = os.environ.get("SPHCUT_CACHE_DIR")
    if where is not None:
        return None if where.strip().lower() in ("", "0", "off", "no", "false") else where
    if numba.config.CACHE_DIR:
        return os.path.join(numba.config.CACHE_DIR, "sphcut")
    return os.path.join(os.path.expanduser("~"), ".cache", "sphcut")


def entry_key(name, build, digest=None):
    """The key of loop `name` of physics build `build` (its repr) under a source digest."""
    text = "\0".join((digest or package_digest(), name, repr(build)))
    return hashlib.sha256(text.encode()).hexdigest()


class _KeyLocator(_CacheLocator):
    """A fixed folder; the key stands in for numba's source stamp."""

    def __init__(self, path, key):
        self._path, self._key, self._py_file = path, key, f"<sphcut loop {key[:12]}>"

    def get_cache_path(self):
        return self._path

    def get_source_stamp(self):
        return self._key

    def get_disambiguator(self):
        return self._key[:20]

    @classmethod
    def from_function(cls, py_func, py_file):
        return None   # never chosen by numba's own search


class _KeyImpl(CompileResultCacheImpl):
    def __init__(self, locator, name):   # no source file to look for: the locator is given
        self._lineno = 0
        self._locator = locator
        self._filename_base = self.get_filename_base(name, getattr(sys, "abiflags", ""))


class KeyedCache(FunctionCache):
    """numba's per-function cache, with the file name and index key taken from `key`."""

    def __init__(self, py_func, path, name, key):
        self._name = repr(py_func)
        self._py_func = py_func
        self._key = key
        self._impl = _KeyImpl(_KeyLocator(path, key), name)
        self._cache_path = path
        self._cache_file = IndexDataCacheFile(cache_path=path,
                                              filename_base=self._impl.filename_base,
                                              source_stamp=key)
        self.enable()

    def _index_key(self, sig, codegen):
        return (sig, codegen.magic_tuple(), self._key)

    def load_overload(self, sig, target_context):
        # an entry that cannot be read (cut short by a full disk or a killed process, or
        # written by another build of the libraries) is compiled anew, never a failed run
        try:
            return super().load_overload(sig, target_context)
        except Exception as err:
            warnings.warn(f"sphcut: compiling {self._impl.filename_base} again: its cached code "
                          f"in {self._cache_path} could not be loaded ({err!r})")
            return None

    def save_overload(self, sig, data):
        try:
            super().save_overload(sig, data)
        except Exception as err:   # the run goes on; the next one compiles again
            warnings.warn(f"sphcut: {self._impl.filename_base} not cached in "
                          f"{self._cache_path} ({err!r})")


def keyed(dispatcher, name, build=None):
    """The numba dispatcher, its compiled code kept on disk under entry_key(name, build) (see
    the module's doc); unchanged where caching is off, the folder cannot be written or numba
    does not compile (NUMBA_DISABLE_JIT=1 leaves plain functions)."""
    path = cache_dir()
    if path is None or not hasattr(dispatcher, "py_func"):
        return dispatcher
    try:
        os.makedirs(path, exist_ok=True)
    except OSError:
        return dispatcher
    if not os.access(path, os.W_OK):
        return dispatcher
    try:
        dispatcher._cache = KeyedCache(dispatcher.py_func, path, name, entry_key(name, build))
    except Exception as err:   # numba's cache internals changed: compile, as without a cache
        warnings.warn(f"sphcut: {name} is compiled in every process: numba's cache could not be "
                      f"set up ({err!r})")
    return dispatcher
