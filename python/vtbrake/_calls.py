"""The factory of the handle classes' C calls (private module).

Most methods of Vehicle, Track, Contact, Coupler and Integrator do one
thing: call one libvtbrake function on the handle, raise the VtbError of a
non-zero status, and return the out-parameters.  Rather than writing that
out once per function, each class lists its calls in a table, and
:func:`install` builds the methods from it::

    install(Integrator, {
        # name: what it calls                             built method
        "_wheel": Reader("vtb_integrator_get_wheel"),   # (self, k, key) -> float
        "_option_bounds": Reader("vtb_integrator_option_bounds", outs=2),
        "_set_option_c": Call("vtb_integrator_set_option"),  # (self, key, value)
        "_get_state": Arrays("vtb_integrator_get_state", NUM_DOF),
        "set_step_callback": Callback("vtb_integrator_set_callback",
                                      STEP_CALLBACK, "step", doc="..."),
    })

A built method passes ``self._h`` and its own arguments on to the C
function, in that order, followed by the out-parameters; on a non-zero
status it raises through ``self._fail(status, c_name, message)``.  Adding a
C call to a class is one row of its table (and its prototype in _lib.py).

The attribute tables of keyed quantities (Vehicle.mc, Integrator.speed,
Wheel.creepage, ...) are built the same way, by :func:`keyed_properties`.
"""

import operator
import weakref
from ctypes import byref, c_double

from . import _arrays
from ._lib import PROTOTYPES, L


def _checked(c_name, message):
    """fail(self, status, args): raise the handle's error for a non-zero
    status of c_name called with args."""
    def fail(self, s, args):
        self._fail(s, c_name, None if message is None else message % args)
    return fail


def _arity(c_name, outs):
    """The number of arguments a built method passes on: the C function's
    parameters (its prototype in _lib.py) less the handle and the outs."""
    return len(PROTOTYPES[c_name][1]) - 1 - outs


def _exact(template, nargs, env, c_name):
    """The method of template with nargs named arguments a0, a1, ...

    The hot calls (a quantity, a wheel quantity, a torque: ~0.5 us each)
    get the C function's own arity rather than ``*args``: ctypes is about
    0.13 us slower through ``fn(h, *args)``.  As namedtuple does, the
    source is made for the arity and compiled once per method."""
    names = ["a%d" % i for i in range(nargs)]
    src = template.format(params="".join(", " + n for n in names),
                          args="".join(n + ", " for n in names))
    scope = dict(env)
    exec(compile(src, "<vtbrake._calls: %s>" % c_name, "exec"), scope)
    return scope["method"]


_READ_ONE = """
def method(self{params}):
    v = ctype()
    s = fn(self._h{params}, byref(v))
    if s != 0:
        fail(self, s, ({args}))
    return v.value if conv is None else conv(v.value)
"""

_CALL = """
def method(self{params}):
    s = fn(self._h{params})
    if s != 0:
        fail(self, s, ({args}))
"""


class Reader:
    """A getter: ``method(self, *args)`` calls ``c_name(h, *args, &out...)``
    and returns the out-value, conv(value) if conv is given, or a tuple of
    ``outs`` values.  ``message % args`` replaces the handle's errmsg() in
    the error (for calls that fail without setting it)."""

    def __init__(self, c_name, ctype=c_double, outs=1, conv=None, message=None):
        self.c_name, self.ctype, self.outs = c_name, ctype, outs
        self.conv, self.message = conv, message

    def build(self, name):
        fn, ctype, outs = getattr(L, self.c_name), self.ctype, self.outs
        fail = _checked(self.c_name, self.message)
        if outs == 1:
            env = dict(fn=fn, ctype=ctype, conv=self.conv, fail=fail, byref=byref)
            return _exact(_READ_ONE, _arity(self.c_name, 1), env, self.c_name)

        def method(self, *args):
            vs = [ctype() for _ in range(outs)]
            s = fn(self._h, *args, *[byref(v) for v in vs])
            if s != 0:
                fail(self, s, args)
            return tuple(v.value for v in vs)
        return method


class Call:
    """A call without out-parameters: ``method(self, *args)`` calls
    ``c_name(h, *args)`` and returns None."""

    def __init__(self, c_name, message=None):
        self.c_name, self.message = c_name, message

    def build(self, name):
        env = dict(fn=getattr(L, self.c_name), fail=_checked(self.c_name, self.message))
        return _exact(_CALL, _arity(self.c_name, 0), env, self.c_name)


class Arrays:
    """A reader of ``count`` double arrays of ``size`` values each:
    ``method(self, *args)`` calls ``c_name(h, *args, a_1, ..., a_count)``
    and returns the tuple of ndarrays, reshaped to shape if given.  With
    size None the first argument is the size (and is passed on to C, as
    ``vtb_integrator_get_supports(h, n, ...)`` takes it)."""

    def __init__(self, c_name, size=None, count=3, shape=None):
        self.c_name, self.size, self.count, self.shape = c_name, size, count, shape

    def build(self, name):
        fn, size, count, shape = getattr(L, self.c_name), self.size, self.count, self.shape
        fail = _checked(self.c_name, None)

        def method(self, *args):
            n = args[0] if size is None else size
            bufs = [_arrays.OutArray(n) for _ in range(count)]
            s = fn(self._h, *args, *[b.ptr for b in bufs])
            if s != 0:
                fail(self, s, args)
            return tuple(b.result(shape) for b in bufs)
        return method


def status_of(rc):
    """The C int a callback's Python return value stands for."""
    if rc is None or rc is False:
        return 0
    if rc is True:
        return 1
    try:
        r = operator.index(rc)
    except TypeError:
        raise TypeError("a vtbrake callback must return None, a bool or an int, got %r"
                        % (rc,)) from None
    if -2**31 <= r < 2**31:
        return r
    return 1 if r > 0 else -1


class Callback:
    """The setter of a C callback: ``method(self, fn)`` registers a ctypes
    thunk of type ``prototype`` with ``c_name(h, thunk, NULL)`` (None
    removes it).  The thunk calls ``fn(integrator, *c_args)`` (the C
    arguments between the handle and the user pointer), turns its return
    value into the C status (status_of), and keeps any exception in
    ``integrator._cb_error`` for the stepping call to re-raise, as C must
    not be unwound.  The Python fn and the thunk are kept in
    ``self._<slot>_fn`` and ``self._<slot>_c`` (a thunk replaced from
    inside a callback in ``self._retired`` until the step returns).
    ``guard`` sets ``self._in_iteration`` while fn runs."""

    def __init__(self, c_name, prototype, slot, guard=False, doc=None):
        self.c_name, self.prototype, self.slot = c_name, prototype, slot
        self.guard, self.doc = guard, doc

    def build(self, name):
        fn_set, prototype, guard = getattr(L, self.c_name), self.prototype, self.guard
        c_name, fn_attr, c_attr = self.c_name, "_%s_fn" % self.slot, "_%s_c" % self.slot

        def method(self, fn):
            if fn is None:
                thunk = prototype()  # NULL
            else:
                if not callable(fn):
                    raise TypeError("%s: %r is not callable" % (name, fn))
                ref = weakref.ref(self)

                def trampoline(_handle, *rest):
                    it = ref()
                    if it is None:
                        return -1
                    if guard:
                        it._in_iteration = True
                    try:
                        return status_of(fn(it, *rest[:-1]))
                    except BaseException as e:  # must not unwind through C
                        it._cb_error = e
                        return -1
                    finally:
                        if guard:
                            it._in_iteration = False

                thunk = prototype(trampoline)
            s = fn_set(self._h, thunk, None)
            if s != 0:
                self._fail(s, c_name)
            # Keep the ctypes thunk alive as long as C holds it -- and, when
            # it is replaced from inside a callback, until the step returns.
            old = getattr(self, c_attr)
            if self._busy and old is not None:
                self._retired.append(old)
            setattr(self, fn_attr, fn)
            setattr(self, c_attr, thunk if fn is not None else None)
        method.__doc__ = self.doc
        return method


def install(cls, table):
    """Build the methods of table {name: Reader | Call | Arrays | Callback}
    and attach them to cls."""
    for name, spec in table.items():
        method = spec.build(name)
        method.__name__ = name
        method.__qualname__ = "%s.%s" % (cls.__name__, name)
        setattr(cls, name, method)
    return cls


def keyed_property(read, key, doc, conv=float, write=None):
    """A property whose getter is ``read(self, key)`` (conv float: as it is;
    bool: != 0; else conv(value)) and, with write, whose setter is
    ``write(self, key, value)``."""
    if conv is float:
        def fget(self):
            return read(self, key)
    elif conv is bool:
        def fget(self):
            return read(self, key) != 0.0
    else:
        def fget(self):
            return conv(read(self, key))
    fset = None
    if write is not None:
        def fset(self, value):
            write(self, key, value)
    return property(fget, fset, doc=doc)


def keyed_properties(cls, rows, read, write=None, writers=None):
    """One keyed_property per row (name, key, doc[, conv]) of a table, set
    with write, or with writers[name] for the names given there; returns
    {name: key} in table order."""
    names = {}
    writers = writers or {}
    for row in rows:
        name, key, doc = row[:3]
        conv = row[3] if len(row) > 3 else float
        names[name] = key
        setattr(cls, name, keyed_property(read, key, doc, conv, writers.get(name, write)))
    return names
