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

import numbers

from ._lib import c_double_p

#: Kept for scripts that test it: numpy is required, so always True.
HAVE_NUMPY = True

_F64 = np.dtype(np.float64)


def is_number(x):
    """True for one real number: any numbers.Real (int, float, bool, the
    numpy integer and float scalars), a numpy bool, or a 0-d numpy array of
    a real dtype.  Strings, sequences and arrays of more than 0 dimensions
    are not numbers."""
    if isinstance(x, numbers.Real):
        return True
    if isinstance(x, (np.ndarray, np.generic)):
        return x.ndim == 0 and x.dtype.kind in "biuf"
    return False


def real(x, what):
    """float(x) for one real number (see is_number); a TypeError naming
    what for anything else -- a string too, even one that spells a number
    (``"7000"``), and a sequence."""
    if not is_number(x):
        raise TypeError("%s must be a real number, got %r (%s)" % (what, x, type(x).__name__))
    return float(x)


def reals(values, what):
    """A list of floats from a sequence (or 1-D array) of real numbers;
    TypeError naming what for a string or a non-number item."""
    if isinstance(values, (str, bytes)):
        raise TypeError("%s must be a number or a sequence of numbers, got %r" % (what, values))
    try:
        items = list(values)
    except TypeError:
        raise TypeError("%s must be a number or a sequence of numbers, got %r"
                        % (what, values)) from None
    return [real(v, "%s[%d]" % (what, i)) for i, v in enumerate(items)]


# The data addresses of the arrays the zero-copy calls were given, by id:
# {id(a): (a, address, n)}.  Reading ``a.ctypes.data`` costs ~0.7 us, as
# much as the C call, and checking an array ~0.2 us: an array is checked
# once, when it is first given for n values, and its address kept.  An
# entry holds a reference to its array, so the id cannot be reused and
# numpy refuses to resize the array in place (which would move its data);
# the buffer keeps its n * 8 bytes whatever is done to the array's shape or
# dtype afterwards (only ndarray.resize(refcheck=False) could move it: do
# not).  At most _ADDRESSES_MAX entries, the oldest dropped.
_addresses = {}
_ADDRESSES_MAX = 64


def address(a, n, name, writable):
    """The data address of ``a`` as it is -- no copy, no conversion -- for a
    C double array of n values: ``a`` must be a 1-D C-contiguous float64
    numpy array (native byte order) of exactly n values, writable if the C
    call writes it.  TypeError / ValueError otherwise (nothing is
    converted: pass np.ascontiguousarray(a, dtype=float) yourself)."""
    e = _addresses.get(id(a))
    if e is not None and e[0] is a and e[2] == n and (e[3] or not writable):
        return e[1]
    if (not isinstance(a, np.ndarray) or a.dtype is not _F64 or a.ndim != 1
            or not a.flags.c_contiguous):
        raise TypeError("%s must be a 1-D C-contiguous float64 numpy array, got %s"
                        % (name, _describe(a)))
    if a.shape[0] != n:
        raise ValueError("%s has %d values, expected %d" % (name, a.shape[0], n))
    if writable and not a.flags.writeable:
        raise ValueError("%s is read-only" % name)
    if len(_addresses) >= _ADDRESSES_MAX:
        del _addresses[next(iter(_addresses))]
    addr = a.ctypes.data
    _addresses[id(a)] = (a, addr, n, bool(a.flags.writeable))
    return addr


def _describe(a):
    if isinstance(a, np.ndarray):
        return "an array of dtype %s, shape %s%s" % (
            a.dtype, a.shape, "" if a.flags.c_contiguous else ", not contiguous")
    return type(a).__name__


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
