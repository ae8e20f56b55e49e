"""Exceptions raised for the negative status codes of libvtbrake (private
module; re-exported by :mod:`vtbrake`).

Every C status below zero maps to one subclass of :class:`VtbError`; the
subclasses also derive from the closest built-in exception, so that
``except ValueError`` catches a refused parameter value as Python code
expects.
"""

from ._keys import Status


class VtbError(Exception):
    """A libvtbrake call failed.

    Attributes:
        status:   the negative C status code (``vtbrake.Status`` member).
        strerror: ``vtb_strerror(status)``, the library's name of the code.
        errmsg:   the handle's ``*_errmsg()`` text: what was wrong, in words
                  ("torque must be finite and in [0, 1e6] N m, got -3"); ""
                  if the library gave none.
        function: the C function (or Python method) that failed.
    """

    #: the status code of the class (instances carry the actual one)
    code = None

    def __init__(self, status, errmsg="", function="", strerror=None):
        try:
            status = Status(status)
        except ValueError:
            pass
        self.status = status
        self.errmsg = errmsg or ""
        self.function = function or ""
        if strerror is None:
            from . import _lib
            strerror = _lib.strerror(int(status))
        self.strerror = strerror
        super().__init__(self._text())

    def _text(self):
        where = self.function + ": " if self.function else ""
        if self.errmsg:
            return "%s%s (%s)" % (where, self.errmsg, self.strerror)
        return "%s%s" % (where, self.strerror)

    def __reduce__(self):
        return (type(self), (self.status, self.errmsg, self.function, self.strerror))


class VtbNullError(VtbError):
    """VTB_E_NULL: a required pointer was NULL (from Python: a closed handle)."""
    code = Status.E_NULL


class VtbInvalidError(VtbError, ValueError):
    """VTB_E_INVALID: an argument value is invalid."""
    code = Status.E_INVALID


class VtbKeyError(VtbError, LookupError):
    """VTB_E_KEY: unknown parameter or quantity key."""
    code = Status.E_KEY


class VtbRangeError(VtbError, IndexError):
    """VTB_E_RANGE: an index or position is out of range (a wheel index, a
    monitor index, a wheel running off the end of a long track)."""
    code = Status.E_RANGE


class VtbMemoryError(VtbError, MemoryError):
    """VTB_E_NOMEM: out of memory."""
    code = Status.E_NOMEM


class VtbStateError(VtbError, RuntimeError):
    """VTB_E_STATE: the call is not allowed in the handle's current state
    (an option set after the run was prepared, stepping a failed integrator,
    stepping from inside the step callback, ...)."""
    code = Status.E_STATE


class VtbSimulationError(VtbError, RuntimeError):
    """Base of the failures of the simulation itself: solver, convergence,
    non-finite numbers.  The integrator is then in its failed state: the
    last completed step stays readable; reset() to run again."""


class VtbSolverError(VtbSimulationError):
    """VTB_E_SOLVER: a linear solver failed (matrix not SPD)."""
    code = Status.E_SOLVER


class VtbConvergenceError(VtbSimulationError):
    """VTB_E_CONVERGENCE: the vehicle/track iteration did not converge."""
    code = Status.E_CONVERGENCE


class VtbNumericError(VtbSimulationError, ArithmeticError):
    """VTB_E_NUMERIC: a non-finite number arose."""
    code = Status.E_NUMERIC


class VtbCallbackError(VtbError, RuntimeError):
    """VTB_E_CALLBACK: a host callback returned non-zero.  A Python callback
    that *raises* makes step()/run_until_stop() re-raise that exception
    instead; this one is raised when a callback returned a non-zero value."""
    code = Status.E_CALLBACK


class VtbClosedError(VtbNullError, ValueError):
    """The Python object was closed (close(), the end of a ``with`` block):
    its C handle is freed and it cannot be used again -- create a new one.
    A ValueError, as Python's own operations on a closed file are; status
    VTB_E_NULL (what the C library says of the NULL handle)."""

    def _text(self):
        where = self.function + ": " if self.function else ""
        return "%s%s: the object was closed and its C handle freed; create a new one" % (
            where, self.errmsg or "closed")


class StopRun(Exception):
    """Raise from a step or iteration callback to end stepping early
    *without* an error: step()/run_until_stop() return normally, the state
    left at the last completed step."""


_BY_STATUS = {cls.code: cls for cls in (
    VtbNullError, VtbInvalidError, VtbKeyError, VtbRangeError, VtbMemoryError,
    VtbStateError, VtbSolverError, VtbConvergenceError, VtbNumericError,
    VtbCallbackError)}


def error_class(status):
    """The VtbError subclass for a status code (VtbError for unknown codes)."""
    return _BY_STATUS.get(status, VtbError)


def make_error(status, errmsg="", function=""):
    return error_class(status)(status, errmsg, function)
