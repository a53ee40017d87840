"""Compile CUDA kernels to PTX on a machine without a GPU (CI, a workstation).

numba-cuda 0.30 asks the current device for its compute capability whenever a kernel calls a
function (CUDADispatcher.compile_device), which initialises the driver; numba's maintainers hold
that compile_ptx should not (numba/numba#8387). This is the one place that works around it:
it answers with a fixed compute capability, and only where no GPU (and no simulator) is present.
tests/engine/test_cuda.py checks that it still works with the installed numba-cuda.
"""


class _OfflineDevice:
    def __init__(self, cc):
        self.compute_capability = cc


def enable_offline_ptx(cc=(9, 0)):
    """Let compile_ptx run without a driver; True when the shim was installed."""
    from numba import cuda
    import numba.cuda.dispatcher as dispatcher
    if cuda.is_available():     # a real GPU or the simulator: leave numba alone
        return False
    dispatcher.get_current_device = lambda: _OfflineDevice(cc)
    return True


def compile_ptx(options, name, cc=(9, 0), scan_threads=512):
    """PTX of one sphcut kernel for one physics build (needs the NVVM and NVRTC wheels)."""
    from numba import cuda

    from .cuda_kernels import kernel_functions, signatures
    enable_offline_ptx(cc)
    fn = kernel_functions(options, scan_threads)[name]
    ptx, _ = cuda.compile_ptx(fn, signatures(options)[name], cc=cc)
    return ptx


def type_check(options, name, cc=(9, 0), scan_threads=512):
    """Type and lower one kernel to NVVM IR (needs numba-cuda only, no toolkit wheels)."""
    from numba import types
    from numba.cuda.compiler import compile_cuda

    from .cuda_kernels import kernel_functions, signatures
    enable_offline_ptx(cc)
    fn = kernel_functions(options, scan_threads)[name]
    return compile_cuda(fn, types.void, signatures(options)[name], cc=cc)
