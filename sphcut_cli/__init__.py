"""sphcut: SPH simulation of orthogonal cutting and identification of μ(T) friction constants."""

from .engine.compile_cache import process_unique_ids

# before anything of sphcut compiles: numba's function ids drawn per process, so that code loaded
# from a cache never links against code compiled here
process_unique_ids()

__version__ = "0.1.0"
