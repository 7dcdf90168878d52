"""Keeping freed heap memory in the process, for numpy's large temporaries (glibc only).

Kept for a measured reason: glibc gives freed memory at the top of the heap back to the system
as soon as 128 KiB is free, so a batched evaluation page-faults its temporaries of a few
hundred KiB back in on every call; raising M_TOP_PAD (with M_MMAP_THRESHOLD fixed at 32 MiB)
made ``Interpolator.metrics`` on 1,000 candidates about four times faster on a 2-core machine
(``benchmarks/bench_spline.py``, docs/performance.md).

This is a process-wide allocator setting, so the library never makes it on import: the
``jerklib`` command line calls ``keep_freed_memory()`` at start, and so can a user's program.
"""

import ctypes
import ctypes.util
import functools

__all__ = ["keep_freed_memory"]


@functools.cache
def keep_freed_memory(pad_bytes: int = 64 << 20) -> bool:
    """Ask glibc to keep up to ``pad_bytes`` of freed heap memory mapped (M_TOP_PAD).

    Returns True if the setting was applied, False where it is not available (no glibc).
    Idempotent.
    """
    try:
        mallopt = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6").mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes = [ctypes.c_int, ctypes.c_int]
    mallopt.restype = ctypes.c_int
    # M_TOP_PAD (-2 in glibc's malloc.h); setting it turns off glibc's dynamic mmap threshold,
    # so fix M_MMAP_THRESHOLD (-3) too: blocks below it come from the (padded) heap.
    return mallopt(-2, int(pad_bytes)) == 1 and mallopt(-3, 32 << 20) == 1
