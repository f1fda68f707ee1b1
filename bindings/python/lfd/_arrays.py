"""Conversions between Python values and the float/double arrays of the ABI.

numpy is optional: with numpy importable (and LFD_NO_NUMPY unset) results
are numpy arrays; otherwise they are lists. Inputs may be lists, tuples,
numbers, numpy arrays or anything numpy can convert.
"""

import ctypes
import os

from . import _native as N

if os.environ.get("LFD_NO_NUMPY"):
    np = None
else:
    try:
        import numpy as np
    except ImportError:  # numpy is optional
        np = None

HAVE_NUMPY = np is not None


def _flatten(values):
    if isinstance(values, (int, float)):
        return [float(values)]
    out = []
    for v in values:
        if isinstance(v, (list, tuple)) or (hasattr(v, "__len__") and not isinstance(v, str)):
            out.extend(_flatten(v))
        else:
            out.append(float(v))
    return out


class FloatIn:
    """A read-only float buffer holding `values`, checked to have n values."""

    def __init__(self, values, n, what, ctype=ctypes.c_float):
        if values is None:
            N.fail(N.E_INVALID_ARGUMENT, "%s is None, expected %d values" % (what, n))
        if np is not None:
            dtype = np.float32 if ctype is ctypes.c_float else np.float64
            self._array = np.ascontiguousarray(np.asarray(values, dtype=dtype).reshape(-1))
            count = self._array.size
            self.ptr = self._array.ctypes.data_as(ctypes.POINTER(ctype))
        else:
            flat = _flatten(values)
            count = len(flat)
            self._array = (ctype * max(count, 1))(*flat)
            self.ptr = ctypes.cast(self._array, ctypes.POINTER(ctype))
        if count != n:
            N.fail(N.E_DIMENSION, "%s has %d values, expected %d" % (what, count, n))


class FloatOut:
    """A writable buffer of n values that becomes a numpy array or list."""

    def __init__(self, n, ctype=ctypes.c_float):
        self.n = n
        if np is not None:
            dtype = np.float32 if ctype is ctypes.c_float else np.float64
            self._array = np.zeros(max(n, 1), dtype=dtype)
            self.ptr = self._array.ctypes.data_as(ctypes.POINTER(ctype))
        else:
            self._array = (ctype * max(n, 1))()
            self.ptr = ctypes.cast(self._array, ctypes.POINTER(ctype))

    def value(self, shape=None):
        """The values, reshaped to `shape` (rows, cols) if given."""
        if np is not None:
            out = self._array[:self.n]
            return out.reshape(shape) if shape is not None else out
        values = list(self._array)[:self.n]
        if shape is None:
            return values
        rows, cols = shape
        return [values[r * cols:(r + 1) * cols] for r in range(rows)]


def copy_from_pointer(ptr, n):
    """n floats at a C pointer (valid only now) as a numpy array or list."""
    if np is not None:
        return np.ctypeslib.as_array(ptr, shape=(n,)).copy() if n else np.zeros(0, np.float32)
    return [ptr[i] for i in range(n)]


def copy_to_pointer(values, ptr, n, what):
    """Writes exactly n floats from values to a C pointer; LFDError if the
    count differs."""
    src = FloatIn(values, n, what, ctype=ptr._type_)
    ctypes.memmove(ptr, src.ptr, n * ctypes.sizeof(ptr._type_))


def rows_of(values, cols, what):
    """Number of rows of a batch given as (n, cols) or flat n*cols values."""
    if np is not None:
        size = np.asarray(values).size
    else:
        size = len(_flatten(values))
    if cols == 0 or size % cols != 0:
        N.fail(N.E_DIMENSION, "%s has %d values, not a multiple of %d" % (what, size, cols))
    return size // cols
