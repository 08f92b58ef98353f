"""Compilation management for the numba kernels.

:func:`entry_point` gives an ``inline="always"`` kernel a second, separately compiled face: a
function the callers CALL instead of splicing its IR into theirs. numba's IR inlining copies the
callee into every call site and types and optimises each copy again (and again in every caller
above it, as numba re-optimises linked-in code at each level), which made the station kernels
take minutes to compile on a cold cache; one compiled entry per flag set is typed and optimised
once. The entry is compiled with the flags it is given (``fastmath`` must match that of the
kernels that used to inline it, so that results stay bit-identical) and has its own name, hence
its own file in numba's on-disk cache.
"""

from __future__ import annotations

import types

from numba import njit


def entry_point(kernel, name: str, **options):
    """A cached, non-inlined numba dispatcher of ``kernel``'s Python function named ``name``.

    The function's globals are shared, so the kernels it calls are the same dispatchers (inlined
    into the entry where they are ``inline="always"``).

    Parameters
    ----------
    kernel : numba dispatcher or function
        The kernel whose Python function is compiled again.
    name : str
        The entry's name (its ``__qualname__``, hence its numba cache file).
    **options
        Passed to :func:`numba.njit` (e.g. ``fastmath=True``); ``cache=True`` always.

    Returns
    -------
    numba dispatcher
        Compiled lazily, on its first call, for the argument types of that call.
    """
    py_func = getattr(kernel, "py_func", kernel)
    func = types.FunctionType(py_func.__code__, py_func.__globals__, name, py_func.__defaults__,
                              py_func.__closure__)
    func.__qualname__ = name
    func.__module__ = py_func.__module__
    func.__doc__ = py_func.__doc__
    return njit(cache=True, **options)(func)
