"""Conversions between Python sequences / numpy arrays and C double arrays
(private module).

numpy is a dependency of the package (see the package docstring's rule on
return values): every array argument goes to C through
:func:`as_c_array`, every array-valued result comes back as a
``numpy.ndarray`` made here.
"""

try:
    import numpy as np
except ImportError as e:  # say what is missing, not just where
    raise ImportError("vtbrake needs numpy (Debian: python3-numpy; pip: numpy), which this "
                      "Python cannot import: %s" % e) from e

from ._lib import c_double_p

#: Kept for scripts that test it: numpy is required, so always True.
HAVE_NUMPY = True


def as_c_array(values, name):
    """(n, pointer, keep-alive object) for a 1-D sequence of floats.

    numpy arrays of any real dtype and any strides are accepted (converted to
    a contiguous float64 copy when needed); so are lists, tuples, ranges and
    other iterables of numbers.
    """
    try:
        a = np.ascontiguousarray(values, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise TypeError("%s must be a 1-D sequence of numbers: %s" % (name, e)) from None
    if a.ndim != 1:
        raise ValueError("%s must be 1-D, got an array of shape %s" % (name, a.shape))
    return a.size, a.ctypes.data_as(c_double_p), a


class OutArray:
    """A C double buffer of n values: .ptr for C, .result() the ndarray."""

    __slots__ = ("n", "ptr", "_buf")

    def __init__(self, n):
        self.n = n
        self._buf = np.empty(n, dtype=np.float64)
        self.ptr = self._buf.ctypes.data_as(c_double_p)

    def result(self, shape=None):
        """The buffer as a float64 ndarray (reshaped to shape if given)."""
        return self._buf.reshape(shape) if shape is not None else self._buf


def to_array(values):
    """A list of values (or of rows) as a float64 ndarray."""
    return np.asarray(values, dtype=np.float64)


def collect(read, key, n, conv=float):
    """[read(k, key) for k in range(n)] as an ndarray: int64 when conv is int
    (the quantity is a count or an index), float64 otherwise."""
    return np.array([read(k, key) for k in range(n)],
                    dtype=np.int64 if conv is int else np.float64)
