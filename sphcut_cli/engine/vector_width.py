"""How many values the compiler's vectors hold on this CPU: the pair blocks round their pair
count up to it (engine.pair_sums)."""

# CPUs on which the compiler (LLVM) uses 512-bit vectors by default; on Intel's AVX-512 chips it
# prefers 256-bit ones
WIDE_VECTOR_CPUS = ("znver4", "znver5")


def vector_lanes(itemsize):
    """Values of itemsize bytes in one of the compiler's vectors on this CPU (numba's target:
    NUMBA_CPU_NAME and NUMBA_CPU_FEATURES where set, else the host's)."""
    import llvmlite.binding as llvm
    from numba.core import config
    name = config.CPU_NAME or llvm.get_host_cpu_name()
    features = config.CPU_FEATURES
    if features is None:
        avx2 = llvm.get_host_cpu_features().get("avx2", False)
    else:
        avx2 = "+avx2" in features.split(",")
    bits = 512 if name in WIDE_VECTOR_CPUS and "-prefer-256-bit" not in (features or "") else (
        256 if avx2 else 128)
    return bits // (8 * itemsize)
