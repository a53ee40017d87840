"""What a batch takes of a GPU's memory, and how many grid points fit in what the device has free.

Counted from the arrays the CUDA engine allocates (engine.cuda): per particle the state s, the
saved state s0, the rates d, aux, contact and integer columns and the reorder spare of each, the
sort's perm and where, the neighbour lists' counts, cursor, starts, reference positions and
their entries (engine.neighbour_lists, at the default 2h + skin = 3.2 dx); per cell the count,
start and cursor of the cell sort. Every entry is 8 bytes.
"""
from ..physics.layout import N_AUX, N_CONTACT, N_INT, N_RATES, N_STATE
from .neighbour_lists import neighbour_capacity

LIST_RADIUS_OVER_DX = 3.2   # 2h + skin at the defaults, h = 1.5 dx, skin 0.2 dx
# per particle, besides the lists' entries (neighbour_capacity): each reordered array and its
# spare; perm, where; the lists' count, cursor, starts; the reference positions
DEVICE_BYTES_PER_PARTICLE = 8 * (2 * (N_STATE + N_RATES + N_RATES + N_AUX + N_CONTACT + N_INT)
                                 + 2 + 3 + 2)
# count, cursor, start; start and the lists' starts have one entry more, and the drift is one
DEVICE_BYTES_PER_CELL = 8 * 3
# the rest stays free for the context, the compiled kernels and the driver's own allocations
DEVICE_SHARE = 0.8


def batch_device_bytes(n_particles, n_cells):
    """Bytes the CUDA engine allocates for a batch of n_particles over n_cells cells."""
    return (n_particles * DEVICE_BYTES_PER_PARTICLE
            + 8 * neighbour_capacity(n_particles, LIST_RADIUS_OVER_DX)
            + n_cells * DEVICE_BYTES_PER_CELL + 3 * 8)


def points_that_fit(particles_per_point, cells_per_point, free_bytes, share=DEVICE_SHARE):
    """How many grid points of this size fit in `share` of free_bytes of device memory (≥ 0)."""
    per_point = batch_device_bytes(particles_per_point, cells_per_point)
    return int(share * free_bytes // per_point)


def device_free_bytes():
    """Free memory of the current CUDA device [bytes]; needs a GPU."""
    from numba import cuda
    free, _total = cuda.current_context().get_memory_info()
    return int(free)
