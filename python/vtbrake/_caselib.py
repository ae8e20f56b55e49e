"""The tools' case library, libvtbcase.so (tools/vtbcase.h), by ctypes
(private module): the one case model -- case files, vtbrake-run's flags,
resolution, the printed case, the composed handles and the run loop --
that vtbrake-run and vtbrake-sweep use too.

Where it is looked for: ``$VTBRAKE_CASE_LIBRARY`` (a path), else what
meson recorded in _buildinfo.py (the build tree's copy), else the file
beside this package (the installed copy).  A package built without the
tools (-Dtools=false) has none: load_case, run_case, setup_case and sweep
then raise ImportError saying so.
"""

import ctypes
import os
from ctypes import POINTER, byref, c_char_p, c_double, c_int, c_size_t, c_void_p

from ._errors import VtbInvalidError, make_error
from ._lib import L

_ERR = 2048
_E_OUTPUT = -100  # vtbcase.h's VTBCS_E_OUTPUT: a file of run.out not written
_lib = None
_why = None

_PROTOTYPES = {
    "vtbcs_version": (c_int, []),
    "vtbcs_create": (c_void_p, [c_char_p, c_size_t]),
    "vtbcs_free": (None, [c_void_p]),
    "vtbcs_load_json": (c_int, [c_void_p, c_char_p, c_size_t, c_char_p, c_char_p, c_size_t]),
    "vtbcs_load_file": (c_int, [c_void_p, c_char_p, c_char_p, c_size_t]),
    "vtbcs_flag": (c_int, [c_void_p, c_char_p, c_char_p, c_char_p, c_size_t]),
    "vtbcs_flag_count": (c_int, []),
    "vtbcs_flag_name": (c_char_p, [c_int]),
    "vtbcs_resolve": (c_int, [c_void_p, c_char_p, c_size_t]),
    "vtbcs_print": (c_void_p, [c_void_p, c_int]),
    "vtbcs_string_free": (None, [c_void_p]),
    "vtbcs_build": (c_int, [c_void_p, POINTER(c_void_p), c_char_p, c_size_t]),
    "vtbcs_component": (c_void_p, [c_void_p, c_int, c_int]),
    "vtbcs_run": (c_int, [c_void_p, c_void_p, POINTER(c_double), c_char_p, c_size_t]),
    "vtbcs_summary": (c_void_p, [c_void_p, c_void_p, c_double]),
    "vtbcs_info": (c_int, [c_void_p, c_int]),
    "vtbcs_train_layout": (c_int, [c_int, POINTER(c_double), POINTER(c_double),
                                   POINTER(c_double), c_double, POINTER(c_double),
                                   POINTER(c_double)]),
}


def _candidates():
    env = os.environ.get("VTBRAKE_CASE_LIBRARY")
    if env:
        return [env]
    out = []
    try:
        from . import _buildinfo as bi
    except ImportError:
        bi = None
    if bi is not None and getattr(bi, "CASE_LIBRARY", ""):
        out.append(bi.CASE_LIBRARY)
    name = getattr(bi, "CASE_LIBRARY_NAME", "") or "libvtbcase.so"
    out.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), name))
    return out


def lib():
    """The loaded libvtbcase (ctypes.CDLL); ImportError when there is none."""
    global _lib, _why
    if _lib is not None:
        return _lib
    tried = []
    for path in _candidates():
        if not os.path.exists(path) and os.sep in path:
            tried.append("%s (no such file)" % path)
            continue
        try:
            cdll = ctypes.CDLL(path, use_errno=True)
        except OSError as e:
            tried.append("%s (%s)" % (path, e))
            continue
        for name, (res, args) in _PROTOTYPES.items():
            fn = getattr(cdll, name)
            fn.restype, fn.argtypes = res, args
        if cdll.vtbcs_version() != 1:
            tried.append("%s (vtbcase surface %d, not 1)" % (path, cdll.vtbcs_version()))
            continue
        _lib = cdll
        return _lib
    raise ImportError("vtbrake: the case library libvtbcase.so (tools/vtbcase.h) was not "
                      "found: load_case, run_case, setup_case and sweep need the package built "
                      "with the tools (meson -Dtools=true); tried: " + "; ".join(tried))


def flag_names():
    """vtbrake-run's case flags, long names without "--" ("speed-kmh")."""
    c = lib()
    return [c.vtbcs_flag_name(k).decode() for k in range(c.vtbcs_flag_count())]


def train_layout(length, lc, lt, spacing):
    """(start chainage, ring length or None) that the case model gives a
    train of these cars (their length, lc, lt; front to rear) on support
    spacing `spacing` when neither is given (tools/case.c's
    vtbc_train_layout(): what vtbrake-run --cars N resolves).  The ring is
    None for fewer than 2 cars (the library's 120 m)."""
    n = len(length)
    arrays = [(c_double * max(1, n))(*[float(x) for x in a]) for a in (length, lc, lt)]
    start, ring = c_double(), c_double()
    if lib().vtbcs_train_layout(n, *arrays, float(spacing), byref(start), byref(ring)) != 0:
        raise ValueError("a train has 0..64 cars, got %d" % n)
    return start.value, None if ring.value != ring.value else ring.value


def _text(ptr):
    if not ptr:
        return None
    try:
        return ctypes.string_at(ptr).decode("utf-8")
    finally:
        lib().vtbcs_string_free(ptr)


def _bytes(s):
    return os.fsencode(s) if isinstance(s, (bytes, os.PathLike)) else str(s).encode("utf-8")


class Session:
    """One case in libvtbcase: defaults, then a case file, then flags.
    Bad input raises ValueError with vtbrake-run's one line (without its
    "vtbrake-run: "); a value the library refuses, VtbInvalidError (a
    ValueError) with that line as its errmsg."""

    def __init__(self):
        c = lib()
        self._c = c
        self._err = ctypes.create_string_buffer(_ERR)
        self._s = c.vtbcs_create(self._err, _ERR)
        if not self._s:
            raise MemoryError(self._err.value.decode("utf-8", "replace"))

    def close(self):
        if getattr(self, "_s", None):
            self._c.vtbcs_free(self._s)
            self._s = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __del__(self):
        self.close()

    def _check(self, rc, library=False):
        if rc == 0:
            return
        msg = self._err.value.decode("utf-8", "replace")
        if rc == 2 and library:
            raise VtbInvalidError(-2, msg, "")
        if rc == 2:
            raise ValueError(msg)
        raise RuntimeError("vtbrake case library: " + msg)

    def load_json(self, text, name=None):
        data = text.encode("utf-8")
        self._check(self._c.vtbcs_load_json(self._s, data, len(data),
                                            None if name is None else _bytes(name),
                                            self._err, _ERR))

    def load_file(self, path):
        self._check(self._c.vtbcs_load_file(self._s, _bytes(path), self._err, _ERR))

    def flag(self, name, value):
        self._check(self._c.vtbcs_flag(self._s, _bytes(name), _bytes(value), self._err, _ERR))

    def resolve(self):
        self._check(self._c.vtbcs_resolve(self._s, self._err, _ERR))

    def print(self, resolved):
        text = _text(self._c.vtbcs_print(self._s, 1 if resolved else 0))
        if text is None:
            raise RuntimeError("vtbrake case library: cannot write the case as JSON")
        return text

    def info(self, what):
        """0: the summary has "rail"; 1: run.mode static; 2: the cars;
        3: a running resistance (resistance_energy_J); 4: run.out set."""
        return self._c.vtbcs_info(self._s, what)

    def build(self):
        """The prepared Integrator (a Train unless one car) of the resolved
        case, composed as vtbrake-run composes it; the caller owns it."""
        from ._contact import Contact
        from ._integrator import Integrator
        from ._track import Track
        from ._train import Train
        from ._vehicle import Vehicle
        out = c_void_p()
        self._check(self._c.vtbcs_build(self._s, byref(out), self._err, _ERR), library=True)
        n = self.info(2)
        it = (Integrator if n == 1 else Train).__new__(Integrator if n == 1 else Train)
        it._init_fields()
        it._adopt(out.value)

        def borrowed(cls, ptr):
            obj = cls.__new__(cls)
            obj._h, obj._finalizer = ptr, None
            if cls is Track:
                obj._length_given = True
            return obj
        track = borrowed(Track, self._c.vtbcs_component(self._s, 0, 0))
        contact = borrowed(Contact, self._c.vtbcs_component(self._s, 1, 0))
        vehicles = [borrowed(Vehicle, self._c.vtbcs_component(self._s, 2, k)) for k in range(n)]
        it._copied(vehicles, track, contact)
        for obj in [track, contact] + vehicles:
            obj._h = None
        return it

    def run(self, it):
        """Run a built integrator as vtbrake-run does (with run.out, its CSV
        histories there); its wall time, s.  A run that fails raises the
        library's VtbError of that status; a run.out that cannot be written,
        OSError with vtbrake-run's line ("cannot write to DIR: why")."""
        wall = c_double(0.0)
        st = self._c.vtbcs_run(self._s, it._h, byref(wall), self._err, _ERR)
        it._wall = wall.value
        if st == _E_OUTPUT:
            raise OSError(self._err.value.decode("utf-8", "replace"))
        if st != 0:
            raise make_error(st, L.vtb_integrator_errmsg(it._h).decode("utf-8", "replace"),
                             "vtbrake-run's run loop")
        return wall.value

    def summary_json(self, it, wall):
        """vtbrake-run's JSON summary text of a run (the CLI's formats);
        with run.out, the files the summary writes there (rail_envelope.csv
        of a case with the "rail" block)."""
        ctypes.set_errno(0)
        text = _text(self._c.vtbcs_summary(self._s, it._h, wall))
        if text is None:
            e = ctypes.get_errno()
            if e and self.info(4):
                raise OSError(e, "cannot write into the run.out directory: %s" % os.strerror(e))
            raise RuntimeError("vtbrake case library: cannot write the summary")
        return text
