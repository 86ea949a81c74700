"""The allocator's policy of the harness's processes: the suite's (solvers/src/memory.rs).

glibc gives freed memory back to the kernel (the heap's free top above the trim threshold, and
every block above the mmap threshold when it is freed), so a solve that allocates more than that
works on pages the kernel maps and zeroes again. The suite times its own solvers with both
thresholds raised (trim 1 GiB, mmap 32 MiB: freed memory stays with the process); the harness
sets the same two in its Python process, so that the peers, whose native code allocates through
the same glibc malloc, are timed under the same policy. `HQPBENCH_ALLOCATOR=default` keeps glibc's
defaults in both.
"""
from __future__ import annotations

import ctypes
import ctypes.util
import os
import sys

# glibc's malloc.h.
M_TRIM_THRESHOLD = -1
M_MMAP_THRESHOLD = -3
TRIM_THRESHOLD = 1 << 30
MMAP_THRESHOLD = 32 << 20

HELD = "freed memory held by the process (glibc trim threshold 1 GiB, mmap threshold 32 MiB)"
GLIBC_DEFAULT = "glibc's default allocator policy (HQPBENCH_ALLOCATOR=default)"
UNCHANGED = "the allocator's own policy"

_policy = None


def hold_freed_memory() -> str:
    """Sets the policy once (later calls return the first answer) and says which holds."""
    global _policy
    if _policy is not None:
        return _policy
    requested = os.environ.get("HQPBENCH_ALLOCATOR")
    if requested not in (None, "default", "held"):
        print(f"warning: HQPBENCH_ALLOCATOR={requested!r} is neither `default` nor `held`: "
              "freed memory is held", file=sys.stderr)
    if requested == "default":
        _policy = GLIBC_DEFAULT if sys.platform.startswith("linux") else UNCHANGED
        return _policy
    _policy = UNCHANGED
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
            mallopt = libc.mallopt
        except (OSError, AttributeError):
            return _policy
        mallopt.argtypes = [ctypes.c_int, ctypes.c_int]
        mallopt.restype = ctypes.c_int
        if mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD) == 1 and \
                mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD) == 1:
            _policy = HELD
    return _policy
