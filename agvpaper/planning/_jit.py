"""The one way the planners compile their kernels: :func:`jit`, ``numba.njit`` with best-effort caching.

``numba.njit(cache=True)`` raises ``RuntimeError: cannot cache function ...: no locator
available`` when it is applied (that is, at import of the module that defines the kernel) if
no cache directory is writable: neither the package's ``__pycache__`` (a system-wide install),
nor ``NUMBA_CACHE_DIR``, nor the user's cache directory (a container user without a writable
home). :func:`jit` asks for caching and, when numba finds no writable location, compiles the
kernel without caching instead: the package imports and works everywhere, and only the first
call of each kernel in each process is slower (it compiles instead of loading from disk).
Nothing is printed. To get caching back on such a system, point ``NUMBA_CACHE_DIR`` at a
writable directory.

Kernels are also compiled with ``nogil=True`` by default, so that
:func:`agvpaper.planning.batch.plan_many` can run them in parallel threads.

Examples
--------
>>> import numpy as np
>>> from agvpaper.planning._jit import jit
>>> @jit
... def total(a):
...     s = 0.0
...     for v in a:
...         s += v
...     return s
>>> total(np.arange(4.0))
6.0
>>> @jit(nogil=True, inline="always")
... def twice(x):
...     return 2 * x
>>> twice(21)
42
"""

from __future__ import annotations

import numba

__all__ = ["jit"]


def _compile(func, sig: tuple, cache: bool, options: dict):
    if cache:
        try:
            return numba.njit(*sig, cache=True, **options)(func)
        except RuntimeError as exc:  # no writable cache location: compile without caching
            if "no locator available" not in str(exc):
                raise
    return numba.njit(*sig, cache=False, **options)(func)


def jit(signature_or_function=None, *, cache: bool = True, nogil: bool = True, **options):
    """``numba.njit`` with ``cache=True`` (best-effort: never fails for lack of a cache
    location) and ``nogil=True`` as defaults.

    Use it exactly as ``numba.njit``: ``@jit``, ``@jit(inline="always")``,
    ``@jit("float64(float64)")``. Any keyword of ``numba.njit`` is passed on.

    Parameters
    ----------
    signature_or_function : callable, str or numba signature, optional
        The function to compile (``@jit``), or an eager signature as for ``numba.njit``.
    cache : bool, default True
        Ask numba to cache the compiled code on disk; where no location is writable the kernel
        is compiled without caching, silently.
    nogil : bool, default True
        Release the GIL while the kernel runs.
    **options
        Any other ``numba.njit`` option (``inline``, ``fastmath``, ``boundscheck``, ...).

    Returns
    -------
    numba dispatcher, or a decorator when called with options only.
    """
    options["nogil"] = nogil
    if callable(signature_or_function):
        return _compile(signature_or_function, (), cache, options)
    sig = () if signature_or_function is None else (signature_or_function,)

    def decorator(func):
        return _compile(func, sig, cache, options)

    return decorator
