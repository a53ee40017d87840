"""sphcut: SPH simulation of orthogonal cutting and identification of μ(T) friction constants."""

# before anything of sphcut compiles: numba's function ids drawn per process, so that code loaded
# from a cache never links against code compiled here (engine.compile_cache.process_unique_ids)
from .engine import compile_cache as _compile_cache  # noqa: F401

__version__ = "0.1.0"
