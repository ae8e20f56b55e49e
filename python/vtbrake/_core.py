"""The handle classes Vehicle, Track, Contact and Integrator (private module;
re-exported by :mod:`vtbrake`)."""

import operator
import re
import time as _time
import weakref
from ctypes import byref, c_double, c_int, c_int64, c_void_p

from . import _arrays
from ._errors import StopRun, VtbClosedError, VtbInvalidError, VtbStateError, make_error
from ._keys import (ALL_CARS, ALL_WHEELS, MAX_CARS, NUM_DOF, NUM_WHEELS, CarQuantity,
                    ContactKey, ContactLaw, CouplerKey, CouplerQuantity, MonitorQuantity, Option,
                    Quantity, Status, Surface, TrackKey, TrackKind, VehicleKey, WheelQuantity,
                    resolve)
from ._keys import BrakeKey, CarBrakeQuantity, WheelBrakeQuantity
from ._lib import ITERATION_CALLBACK, STEP_CALLBACK, L, errmsg

_E_CALLBACK = int(Status.E_CALLBACK)

#: The library version (vtb_version_number) that introduced a key; keys not
#: listed are 1.0's.  parameters() and energy() leave out what an older
#: 1.x library does not know.
_SINCE = {VehicleKey.LENGTH: 10100, Quantity.ENERGY_COUPLER_DAMPING: 10100,
          Option.STAND_TIME: 10200}


def _known(key):
    return L.version_number >= _SINCE.get(key, 0)


class _Handle:
    """Owns one C handle: frees it exactly once (close(), ``with``, garbage
    collection or interpreter exit, whichever comes first)."""

    _free_name = ""
    _errmsg_name = ""

    def __init__(self):
        self._h = None
        self._finalizer = None

    def _adopt(self, ptr):
        free = getattr(L, self._free_name)
        self._h = ptr
        # weakref.finalize runs at most once and holds no reference to self,
        # so the order in which the garbage collector takes objects (cycles
        # included) does not matter: the C objects do not refer to each
        # other (the integrator copies the components).
        self._finalizer = weakref.finalize(self, free, ptr)

    def close(self):
        """Free the C object now.  Calling it again does nothing; any other
        use afterwards raises VtbClosedError."""
        fin = self._finalizer
        self._h = None
        if fin is not None:
            fin()

    @property
    def closed(self):
        """True once close() was called."""
        return self._h is None

    def __enter__(self):
        if self._h is None:
            raise VtbClosedError(Status.E_NULL, "%s is closed" % type(self).__name__,
                                 type(self).__name__ + ".__enter__")
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    # A shallow copy would share the C handle and free it twice.
    def __copy__(self):
        raise TypeError("a %s cannot be copied: create a new one" % type(self).__name__)

    def __deepcopy__(self, memo):
        self.__copy__()

    def __reduce_ex__(self, protocol):
        raise TypeError("a %s cannot be pickled" % type(self).__name__)

    def _fail(self, status, function, message=None):
        """Raise the VtbError for a failed call on this handle.  message
        replaces the handle's errmsg() for the calls that fail without
        setting it (the keyed getters of libvtbrake 1.0.0 return VTB_E_KEY
        and leave the message of an earlier failure in place)."""
        if self._h is None:
            raise VtbClosedError(status, "%s is closed" % type(self).__name__, function)
        if message is None:
            message = errmsg(getattr(L, self._errmsg_name), self._h)
        raise make_error(status, message, function)

    def _repr_extra(self):
        return ""

    def __repr__(self):
        if self._h is None:
            return "<vtbrake.%s (closed)>" % type(self).__name__
        try:
            extra = self._repr_extra()
        except Exception:  # a repr must not raise
            extra = ""
        return "<vtbrake.%s%s at 0x%x>" % (type(self).__name__, extra, self._h)


def _component(obj, cls, made, who):
    """obj, or a new cls() (appended to made) for None; checked open."""
    if obj is None:
        obj = cls()
        made.append(obj)
    if not isinstance(obj, cls):
        raise TypeError("%s: expected a %s, got %r" % (who, cls.__name__, obj))
    if obj.closed:
        raise VtbClosedError(Status.E_NULL, "the %s is closed" % cls.__name__, who)
    return obj


def _new_handle(create, function, *args):
    out = c_void_p()
    s = create(*args, byref(out))
    if s != 0:
        raise make_error(s, "", function)
    if not out.value:
        raise make_error(Status.E_NOMEM, "returned no handle", function)
    return out.value


def _param(key, doc, kind=float):
    """A read/write attribute for one keyed parameter."""
    if kind is bool:
        def fget(self):
            return self._get(key) != 0.0
    else:
        def fget(self):
            return self._get(key)

    def fset(self, value):
        self._set(key, value)

    return property(fget, fset, doc=doc)


class _Parametrised(_Handle):
    """Shared machinery of the three components: keyed get/set, keyword
    arguments, parameters()."""

    _key_enum = None
    _what_key = "parameter"
    _get_name = ""
    _set_name = ""
    _what = "parameter"
    #: Python attribute name -> key, filled in by _register()
    _names = {}

    def _key(self, key):
        if isinstance(key, str) and key in self._names:
            return self._names[key]
        return resolve(self._key_enum, key, "%s %s" % (type(self).__name__.lower(), self._what))

    def _get(self, key):
        v = c_double()
        s = getattr(L, self._get_name)(self._h, key, byref(v))
        if s != 0:
            self._fail(s, self._get_name, "unknown %s key %d" % (self._what_key, key))
        return v.value

    def _set(self, key, value):
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise TypeError("%s.%s must be a number, got %r"
                            % (type(self).__name__, self._attr_of(key), value)) from None
        s = getattr(L, self._set_name)(self._h, key, value)
        if s != 0:
            self._fail(s, self._set_name)

    def _attr_of(self, key):
        for name, k in self._names.items():
            if k == key:
                return name
        return str(key)

    def get(self, key):
        """A parameter by attribute name, key name or int key."""
        return self._get(self._key(key))

    def set(self, key, value):
        """Set a parameter by attribute name, key name or int key."""
        self._set(self._key(key), value)

    def update(self, **params):
        """Set several parameters by attribute name: ``update(mc=2e4, jc=1e6)``."""
        for name, value in params.items():
            if name not in self._names:
                raise TypeError("%s has no parameter %r; parameters are: %s"
                                % (type(self).__name__, name, ", ".join(self._names)))
            self._set(self._names[name], value)

    def parameters(self):
        """All parameters as a dict {attribute name: value}."""
        return {name: self._get(key) for name, key in self._names.items() if _known(key)}


def _params(cls, table, kinds=None):
    """Attach one property per (name, key, doc) of table to cls."""
    kinds = kinds or {}
    names = {}
    for name, key, doc in table:
        setattr(cls, name, _param(key, doc, kinds.get(name, float)))
        names[name] = key
    cls._names = names
    cls.PARAMETERS = tuple(names)
    return cls


# ---------------------------------------------------------------------------
# Vehicle
# ---------------------------------------------------------------------------

_VEHICLE_PARAMS = [
    ("mc", VehicleKey.MC, "Car body mass, kg (1.94e4)."),
    ("jc", VehicleKey.JC, "Car body pitch inertia, kg m^2 (9.5e5)."),
    ("mt", VehicleKey.MT, "Bogie mass, kg (1100)."),
    ("jt", VehicleKey.JT, "Bogie pitch inertia, kg m^2 (600)."),
    ("mw", VehicleKey.MW, "Wheel (half wheelset) mass, kg (758)."),
    ("jw", VehicleKey.JW, "Wheel spin inertia, kg m^2 (92)."),
    ("ksz", VehicleKey.KSZ, "Secondary vertical stiffness, N/m (2.0e6)."),
    ("csz", VehicleKey.CSZ, "Secondary vertical damping, N s/m (1.2e5)."),
    ("ksx", VehicleKey.KSX, "Secondary longitudinal stiffness, N/m (1.8e5)."),
    ("csx", VehicleKey.CSX, "Secondary longitudinal damping, N s/m (2.5e6)."),
    ("kpz", VehicleKey.KPZ, "Primary vertical stiffness, N/m (2.08e6)."),
    ("cpz", VehicleKey.CPZ, "Primary vertical damping, N s/m (1.0e5)."),
    ("kpx", VehicleKey.KPX, "Primary longitudinal stiffness, N/m (1.0e7)."),
    ("cpx", VehicleKey.CPX, "Primary longitudinal damping, N s/m (1.0e5)."),
    ("lc", VehicleKey.LC, "Half bogie-centre distance, m (8.75)."),
    ("lt", VehicleKey.LT, "Half wheelbase of a bogie, m (1.25)."),
    ("rw", VehicleKey.RW, "Wheel rolling radius, m (0.46)."),
    ("h1", VehicleKey.H1, "Car body CoM above the secondary longitudinal spring, m (0.70)."),
    ("h2", VehicleKey.H2, "Secondary longitudinal spring above the bogie CoM, m (0.40)."),
    ("h3", VehicleKey.H3, "Bogie CoM above the wheel centre, m (0.14)."),
    ("brake_reaction", VehicleKey.BRAKE_REACTION,
     "True: the brake torque reacts on the bogie frame; False (default, as in "
     "the paper): it acts on the wheel only."),
    ("length", VehicleKey.LENGTH,
     "Length over couplers, m (25.0, a high-speed intermediate car such as the "
     "CRH380A's); sets where the next car of a Train sits; must exceed the "
     "wheel span 2 (lc + lt).  Since libvtbrake 1.1."),
]


class Vehicle(_Parametrised):
    """The 21-DOF half vehicle: car body, two bogies, four wheels.

    ``Vehicle(**params)`` starts from the paper's parameters and sets the
    ones given by keyword, e.g. ``Vehicle(mc=2.0e4, rw=0.43)``.  Every
    parameter is an attribute in SI units (``v.mc``, ``v.rw = 0.45``); the
    library checks each value when it is set (VtbInvalidError).

    DOF order of every 21-vector and matrix: 0 z_c, 1 th_c, 2 x_c (car
    body), 3-5 front bogie, 6-8 rear bogie, 9+3k z_wk, 10+3k phi_k, 11+3k
    x_wk for wheel k = 0..3 (front to rear).
    """

    _free_name = "vtb_vehicle_free"
    _errmsg_name = "vtb_vehicle_errmsg"
    _get_name = "vtb_vehicle_get"
    _set_name = "vtb_vehicle_set"
    _key_enum = VehicleKey
    _what_key = "vehicle"

    def __init__(self, **params):
        super().__init__()
        self._adopt(_new_handle(L.vtb_vehicle_create, "vtb_vehicle_create"))
        try:
            self.update(**params)
        except BaseException:
            self.close()
            raise

    @property
    def total_mass(self):
        """Total mass of the half vehicle, kg."""
        v = c_double()
        s = L.vtb_vehicle_total_mass(self._h, byref(v))
        if s != 0:
            self._fail(s, "vtb_vehicle_total_mass")
        return v.value

    def matrices(self):
        """(M, C, K): the 21x21 mass, damping and stiffness matrices (numpy
        arrays, or lists of rows without numpy), in the DOF order above."""
        n = NUM_DOF * NUM_DOF
        bufs = [_arrays.OutArray(n) for _ in range(3)]
        s = L.vtb_vehicle_matrices(self._h, bufs[0].ptr, bufs[1].ptr, bufs[2].ptr)
        if s != 0:
            self._fail(s, "vtb_vehicle_matrices")
        return tuple(b.result((NUM_DOF, NUM_DOF)) for b in bufs)

    def _repr_extra(self):
        return " mc=%g" % self.mc


_params(Vehicle, _VEHICLE_PARAMS, {"brake_reaction": bool})


# ---------------------------------------------------------------------------
# Track
# ---------------------------------------------------------------------------

_TRACK_PARAMS = [
    ("E", TrackKey.E, "Rail Young's modulus, Pa (2.06e11)."),
    ("I", TrackKey.I, "Rail second moment of area, m^4 (3.217e-5)."),
    ("A", TrackKey.A, "Rail cross-section area, m^2 (7.745e-3)."),
    ("m1", TrackKey.M1, "Rail mass per length, kg/m (60.64)."),
    ("spacing", TrackKey.SPACING, "Support spacing = element length, m (0.6)."),
    ("kz1", TrackKey.KZ1, "Vertical support stiffness, N/m (3.43e7)."),
    ("cz1", TrackKey.CZ1, "Vertical support damping, N s/m (3.0e4)."),
    ("kx1", TrackKey.KX1, "Longitudinal support stiffness, N/m (7.5e7)."),
    ("cx1", TrackKey.CX1, "Longitudinal support damping, N s/m (6.0e4)."),
    ("ar", TrackKey.AR, "Rayleigh mass coefficient of the rail, 1/s (0)."),
    ("br", TrackKey.BR, "Rayleigh stiffness coefficient of the rail, s (0)."),
    ("length", TrackKey.LENGTH,
     "Ring length 2L (circular track, default 120 m) or track length (long "
     "track), m; a whole number of support spacings (checked when the "
     "integrator is prepared)."),
    ("elements_per_span", TrackKey.ELEMENTS_PER_SPAN,
     "Euler elements per support span, a whole number 1..32 (1); since 1.1."),
    ("element_bending", TrackKey.ELEMENT_BENDING,
     "1: the loaded element's own bending under each wheel (default); 0: "
     "the nodal shape functions only (libvtbrake 1.0); since 1.1."),
]


class Track(_Parametrised):
    """Rail, supports, line profile and monitor points.

    ``Track(kind="circular", *, gradient=None, irregularity=None,
    monitors=(), **params)``:

    kind          "circular" (a periodic ring the vehicle runs round), "long"
                  (fixed ends, chainage 0 to length) or "rigid" (no rail
                  deflection); or a TrackKind.
    gradient      per mille, positive downhill: a number for the whole line,
                  or a pair (x_start, permille) of sequences -- see
                  set_gradient().
    irregularity  a pair (x, r) of sequences (m), see set_irregularity().
    monitors      chainages (m) of rail monitor points, see add_monitor().
    **params      rail and support parameters by attribute name (E, I, A,
                  m1, spacing, kz1, cz1, kx1, cx1, ar, br, length).

    Sequences may be lists, tuples or numpy arrays.
    """

    _free_name = "vtb_track_free"
    _errmsg_name = "vtb_track_errmsg"
    _get_name = "vtb_track_get"
    _set_name = "vtb_track_set"
    _key_enum = TrackKey
    _what_key = "track"

    def __init__(self, kind="circular", *, gradient=None, irregularity=None, monitors=(),
                 **params):
        super().__init__()
        kind = resolve(TrackKind, kind, "track kind")
        if not isinstance(kind, TrackKind):
            raise ValueError("unknown track kind %d; expected 0..2" % kind)
        self._adopt(_new_handle(L.vtb_track_create, "vtb_track_create", int(kind)))
        try:
            self.update(**params)
            if gradient is not None:
                if isinstance(gradient, (int, float)):
                    self.set_gradient(gradient)
                else:
                    x_start, permille = gradient
                    self.set_gradient(permille, x_start)
            if irregularity is not None:
                x, r = irregularity
                self.set_irregularity(x, r)
            for x in monitors:
                self.add_monitor(x)
        except BaseException:
            self.close()
            raise

    @property
    def kind(self):
        """The track kind (a TrackKind: CIRCULAR, LONG or RIGID)."""
        k = c_int()
        s = L.vtb_track_kind(self._h, byref(k))
        if s != 0:
            self._fail(s, "vtb_track_kind")
        return TrackKind(k.value)

    def set_gradient(self, permille, x_start=None):
        """Piecewise-constant gradient profile, per mille, positive downhill.

        ``set_gradient(5.0)``: 5 per mille everywhere.
        ``set_gradient([0, 5, -2], x_start=[0, 200, 400])``: permille[j]
        from chainage x_start[j] to x_start[j+1]; the first value also
        applies before x_start[0], the last beyond x_start[-1].  x_start
        strictly increasing, |permille| <= 1000.  The profile is copied.
        """
        if isinstance(permille, (int, float)):
            permille = [permille]
            if x_start is None:
                x_start = [0.0]
        n, pg, keep_g = _arrays.as_c_array(permille, "permille")
        if x_start is None:
            if n != 1:
                raise TypeError("set_gradient: x_start is needed for a profile of %d segments"
                                % n)
            x_start = [0.0]
        nx, px, keep_x = _arrays.as_c_array(x_start, "x_start")
        if nx != n:
            raise ValueError("set_gradient: x_start has %d values, permille %d" % (nx, n))
        s = L.vtb_track_set_gradient(self._h, n, px, pg)
        if s != 0:
            self._fail(s, "vtb_track_set_gradient")

    def set_irregularity(self, x, r):
        """Vertical rail irregularity r(x), m (positive raises the rail top),
        sampled at strictly increasing chainages x (m), interpolated
        linearly; at least 2 samples, |r| <= 0.1 m.  A wheel beyond the
        sampled range stops the run with VtbRangeError.  ``x = r = None``
        (or empty sequences) restores the smooth rail.  Copied."""
        if x is None and r is None:
            self.clear_irregularity()
            return
        nx, px, keep_x = _arrays.as_c_array(x, "x")
        nr, pr, keep_r = _arrays.as_c_array(r, "r")
        if nx != nr:
            raise ValueError("set_irregularity: x has %d samples, r %d" % (nx, nr))
        s = L.vtb_track_set_irregularity(self._h, nx, px, pr)
        if s != 0:
            self._fail(s, "vtb_track_set_irregularity")

    def clear_irregularity(self):
        """Restore the smooth rail."""
        s = L.vtb_track_set_irregularity(self._h, 0, None, None)
        if s != 0:
            self._fail(s, "vtb_track_set_irregularity")

    def add_monitor(self, x):
        """Add a rail monitor point at chainage x (m); returns its index (0,
        1, ...).  On the circular track the point is fixed on the ring at x
        mod length."""
        i = c_int()
        s = L.vtb_track_add_monitor(self._h, float(x), byref(i))
        if s != 0:
            self._fail(s, "vtb_track_add_monitor")
        return i.value

    @property
    def monitor_count(self):
        """Number of monitor points."""
        n = c_int()
        s = L.vtb_track_monitor_count(self._h, byref(n))
        if s != 0:
            self._fail(s, "vtb_track_monitor_count")
        return n.value

    def _repr_extra(self):
        return " %s length=%g" % (self.kind.name.lower(), self.length)


_params(Track, _TRACK_PARAMS, {"elements_per_span": int, "element_bending": bool})


# ---------------------------------------------------------------------------
# Contact
# ---------------------------------------------------------------------------

_CONTACT_PARAMS = [
    ("kh", ContactKey.KH, "Hertz coefficient kH, N/m^1.5: P = kH dz^1.5 (about 1.13e11)."),
    ("mu0", ContactKey.MU0, "Maximum friction coefficient mu0."),
    ("ka", ContactKey.KA, "Polach reduction factor kA (adhesion area)."),
    ("ks", ContactKey.KS, "Polach reduction factor kS (slip area)."),
    ("A", ContactKey.A, "Polach A: ratio of the limit friction to mu0, in [0, 1]."),
    ("B", ContactKey.B, "Polach B: friction decay with slip velocity, s/m."),
    ("semi_a", ContactKey.SEMI_A, "Contact ellipse semi-axis a, m (6e-3)."),
    ("semi_b", ContactKey.SEMI_B, "Contact ellipse semi-axis b, m (6e-3)."),
    ("c11", ContactKey.C11, "Kalker coefficient c11 (4.12)."),
    ("G", ContactKey.G, "Shear modulus, Pa (2.06e11 / 2.6)."),
    ("v_min", ContactKey.V_MIN,
     "Creepage regularisation speed, m/s (0.1): creepage = slip / max(v, v_min)."),
    ("rigid_decel", ContactKey.RIGID_DECEL,
     "Deceleration prescribed by the rigid law, m/s^2 (2.55)."),
]

_PRESET_KEYS = (ContactKey.KA, ContactKey.KS, ContactKey.A, ContactKey.B, ContactKey.MU0)
_preset_values = {}


def _preset(surface):
    """The (kA, kS, A, B, mu0) of a surface preset, read from the library."""
    if surface not in _preset_values:
        c = Contact(surface=surface)
        try:
            _preset_values[surface] = tuple(c._get(k) for k in _PRESET_KEYS)
        finally:
            c.close()
    return _preset_values[surface]


class Contact(_Parametrised):
    """Wheel-rail contact: Hertz vertical law plus a longitudinal law.

    ``Contact(surface="dry", law="polach", **params)``: surface loads the
    Polach constants kA, kS, A, B, mu0 of a preset ("dry" or "wet"); law is
    "polach" (creep, large creep, lock and slide) or "rigid" (prescribed
    uniform deceleration rigid_decel); params set constants by attribute
    name (kh, mu0, ka, ks, A, B, semi_a, semi_b, c11, G, v_min,
    rigid_decel), after the preset, so ``Contact(surface="wet", mu0=0.3)``
    is the wet preset with mu0 changed.
    """

    _free_name = "vtb_contact_free"
    _errmsg_name = "vtb_contact_errmsg"
    _get_name = "vtb_contact_get"
    _set_name = "vtb_contact_set"
    _key_enum = ContactKey
    _what_key = "contact"

    def __init__(self, surface="dry", law="polach", **params):
        super().__init__()
        self._adopt(_new_handle(L.vtb_contact_create, "vtb_contact_create"))
        try:
            if surface is not None:
                self.set_surface(surface)
            if law is not None:
                self.law = law
            self.update(**params)
        except BaseException:
            self.close()
            raise

    def set_surface(self, surface):
        """Load the Polach constants of a preset: "dry" (kA 1.00, kS 0.40,
        A 0.40, B 0.60, mu0 0.50) or "wet" (kA 0.30, kS 0.10, A 0.40,
        B 0.20, mu0 0.25); the other constants are left as they are."""
        s = L.vtb_contact_set_surface(self._h, int(resolve(Surface, surface, "surface")))
        if s != 0:
            self._fail(s, "vtb_contact_set_surface")

    @property
    def surface(self):
        """The preset (Surface.DRY or WET) whose five Polach constants the
        contact has now, None if they match neither.  Assigning a name or
        a Surface calls set_surface()."""
        now = tuple(self._get(k) for k in _PRESET_KEYS)
        for s in Surface:
            if _preset(s) == now:
                return s
        return None

    @surface.setter
    def surface(self, value):
        self.set_surface(value)

    @property
    def law(self):
        """The longitudinal law, ContactLaw.POLACH or RIGID (assign a name,
        an int or a ContactLaw)."""
        v = c_int()
        s = L.vtb_contact_law(self._h, byref(v))
        if s != 0:
            self._fail(s, "vtb_contact_law")
        return resolve(ContactLaw, v.value, "contact law")

    @law.setter
    def law(self, value):
        s = L.vtb_contact_set_law(self._h, int(resolve(ContactLaw, value, "contact law")))
        if s != 0:
            self._fail(s, "vtb_contact_set_law")

    def polach_force(self, P, creepage, slip_velocity):
        """(force, mu): the longitudinal creep force magnitude (N) of the
        Polach law for wheel load P (N), creepage and slip velocity (m/s),
        all >= 0, and the friction coefficient mu0 ((1 - A) exp(-B w) + A)."""
        f, mu = c_double(), c_double()
        s = L.vtb_contact_polach_force(self._h, float(P), float(creepage),
                                       float(slip_velocity), byref(f), byref(mu))
        if s != 0:
            self._fail(s, "vtb_contact_polach_force")
        return f.value, mu.value

    def _repr_extra(self):
        surf = self.surface
        return " %s%s" % (self.law.name.lower(), " " + surf.name.lower() if surf is not None
                          else " mu0=%g" % self.mu0)


_params(Contact, _CONTACT_PARAMS)


# ---------------------------------------------------------------------------
# Coupler
# ---------------------------------------------------------------------------

_COUPLER_PARAMS = [
    ("stiffness", CouplerKey.STIFFNESS,
     "Tension stiffness, N/m (5.0e6: half of an assumed 10 MN/m semi-permanent "
     "coupler with its draft gear; the model is a half vehicle on one rail)."),
    ("stiffness_compression", CouplerKey.STIFFNESS_COMPRESSION,
     "Compression stiffness, N/m (5.0e6, as in tension)."),
    ("damping", CouplerKey.DAMPING,
     "Damping, N s/m (5.0e4, about 10 % of critical for two default cars)."),
    ("slack", CouplerKey.SLACK,
     "Total free play, m (0): no force inside +-slack/2 of elongation."),
    ("height", CouplerKey.HEIGHT,
     "Height of the coupler line above the rail top, m (1.0)."),
]


class Coupler(_Parametrised):
    """A coupler between two consecutive car bodies of a Train (libvtbrake
    1.1): a longitudinal spring and damper between the rear coupler point of
    one car and the front coupler point of the next, at ``height`` above the
    rail, with a total free play ``slack``.  Elongation is positive in
    tension; the force is k g(d) + c dd/dt with g(d) = d -+ slack/2 outside
    the free play and no force inside it.  As the vehicle, it is the half
    of a real coupler that one rail's side carries: compare twice a force
    with a coupler's rating.

    ``Coupler(**params)`` starts from the library's defaults and sets the
    ones given by keyword (stiffness, stiffness_compression, damping, slack,
    height), each checked by the library when set (VtbInvalidError).
    """

    _free_name = "vtb_coupler_free"
    _errmsg_name = "vtb_coupler_errmsg"
    _get_name = "vtb_coupler_get"
    _set_name = "vtb_coupler_set"
    _key_enum = CouplerKey
    _what_key = "coupler"

    def __init__(self, **params):
        super().__init__()
        self._adopt(_new_handle(L.vtb_coupler_create, "vtb_coupler_create"))
        try:
            self.update(**params)
        except BaseException:
            self.close()
            raise

    def _repr_extra(self):
        return " stiffness=%g slack=%g" % (self.stiffness, self.slack)


_params(Coupler, _COUPLER_PARAMS)


def hertz_coefficient(E, nu, Rw, Rr):
    """Hertz coefficient kH = sqrt(2/3) E/(1-nu^2) (Rw Rr)^(1/4), N/m^1.5, for
    Young's modulus E, Poisson's ratio nu, wheel radius Rw and rail head
    radius Rr.  VtbInvalidError outside E > 0, 0 <= nu < 1, Rw, Rr > 0."""
    v = L.vtb_hertz_coefficient(float(E), float(nu), float(Rw), float(Rr))
    if v != v:
        raise VtbInvalidError(Status.E_INVALID,
                              "needs E > 0, 0 <= nu < 1, Rw > 0, Rr > 0; got E=%g, nu=%g, "
                              "Rw=%g, Rr=%g" % (E, nu, Rw, Rr), "vtb_hertz_coefficient")
    return v


# ---------------------------------------------------------------------------
# Integrator
# ---------------------------------------------------------------------------

_OPTIONS = [
    ("dt", Option.DT, "Time step, s (2e-4).  Only before the run is prepared."),
    ("beta", Option.BETA, "Newmark beta (0.25).  Only before the run is prepared."),
    ("gamma", Option.GAMMA, "Newmark gamma (0.5).  Only before the run is prepared."),
    ("tolerance", Option.TOLERANCE,
     "Vehicle/track iteration tolerance on every vertical contact force change, N (100)."),
    ("max_iterations", Option.MAX_ITERATIONS, "Vehicle/track iterations allowed a step (50)."),
    ("stop_speed", Option.STOP_SPEED, "Car body speed that ends a stop, m/s (0.01)."),
    ("initial_speed", Option.SPEED,
     "Initial speed v0, m/s (51.39 = 185 km/h); the constructor keyword is "
     "``speed`` (or ``initial_speed``).  Only before the run is prepared."),
    ("brake_time", Option.BRAKE_TIME, "Time of brake application, s (0)."),
    ("brake_rise", Option.BRAKE_RISE,
     "Brake rise time, s (0): the torque grows linearly from 0 at brake_time "
     "to its target at brake_time + brake_rise."),
    ("start_chainage", Option.START_CHAINAGE,
     "Initial chainage of the car body centre, m (50).  Only before the run is prepared."),
    ("stand_time", Option.STAND_TIME,
     "Standstill, s (0): > 0, the train stands with every wheel held for this long "
     "before the run counts as stopped, and a run may start at speed 0; since 1.2.  "
     "Only before the run is prepared."),
]
_OPTION_NAMES = {name: key for name, key, _ in _OPTIONS}
_OPTION_NAMES["speed"] = Option.SPEED

_QUANTITIES = [
    ("time", Quantity.TIME, "Simulated time, s.", float),
    ("steps", Quantity.STEPS, "Steps taken.", int),
    ("iterations", Quantity.ITERATIONS, "Vehicle/track iterations of the last step.", int),
    ("chainage", Quantity.CHAINAGE, "Car body chainage, m.", float),
    ("speed", Quantity.SPEED,
     "Car body speed now, m/s (the initial speed is ``initial_speed``).", float),
    ("deceleration", Quantity.DECELERATION, "Car body deceleration (-acceleration), m/s^2.",
     float),
    ("distance", Quantity.DISTANCE, "Car body travel since brake application, m.", float),
    ("stopped", Quantity.STOPPED, "True once the vehicle has stopped.", bool),
    ("braking_distance", Quantity.BRAKING_DISTANCE,
     "Car body travel from brake application to the stop, m (0 before the stop).", float),
    ("braking_time", Quantity.BRAKING_TIME,
     "Time from brake application to the stop, s (0 before the stop).", float),
    ("mean_deceleration", Quantity.MEAN_DECELERATION,
     "(speed at brake application - stop speed) / braking time, m/s^2.", float),
    ("mean_iterations", Quantity.MEAN_ITERATIONS, "Mean iterations per step.", float),
    ("gradient", Quantity.GRADIENT, "Gradient under the car body, per mille.", float),
    ("speed_at_brake", Quantity.SPEED_AT_BRAKE,
     "Car body speed at brake application, m/s (0 before it).", float),
]
_QUANTITY_NAMES = {name: key for name, key, _, _ in _QUANTITIES}
_QUANTITY_NAMES.update({m.name.lower(): m for m in Quantity})

_ENERGY = [(m.name[len("ENERGY_"):].lower(), m) for m in Quantity
           if m.name.startswith("ENERGY_")]

_WHEEL_QUANTITIES = [
    ("vertical_force", WheelQuantity.VERTICAL_FORCE, "Vertical contact force P, N (>= 0).",
     float),
    ("creep_force", WheelQuantity.CREEP_FORCE,
     "Longitudinal creep force F, N, positive when it brakes the wheel.", float),
    ("creepage", WheelQuantity.CREEPAGE, "Creepage, slip / max(v, v_min).", float),
    ("slip_velocity", WheelQuantity.SLIP_VELOCITY, "Slip velocity v - Rw omega, m/s.", float),
    ("spin_rate", WheelQuantity.SPIN_RATE, "Spin rate omega, rad/s.", float),
    ("locked", WheelQuantity.LOCKED, "True while the brake holds the wheel locked.", bool),
    ("torque", WheelQuantity.TORQUE, "Brake torque acting now, N m.", float),
    ("chainage", WheelQuantity.CHAINAGE, "Contact point chainage, m.", float),
    ("speed", WheelQuantity.SPEED, "Wheel centre speed v, m/s.", float),
    ("friction", WheelQuantity.FRICTION, "Polach friction coefficient mu now.", float),
    ("locked_time", WheelQuantity.LOCKED_TIME, "Total time locked, s.", float),
    ("lock_events", WheelQuantity.LOCK_EVENTS, "Number of times the wheel locked.", int),
    ("release_events", WheelQuantity.RELEASE_EVENTS,
     "Number of times a lock was released.", int),
    ("max_creepage", WheelQuantity.MAX_CREEPAGE, "Largest creepage so far.", float),
    ("max_vertical_force", WheelQuantity.MAX_VERTICAL_FORCE, "Largest P so far, N.", float),
    ("max_creep_force", WheelQuantity.MAX_CREEP_FORCE, "Largest |F| so far, N.", float),
    ("frictional_work", WheelQuantity.FRICTIONAL_WORK, "Integral of F * slip, J.", float),
    ("target_torque", WheelQuantity.TARGET_TORQUE,
     "Commanded target torque, N m (assigning it calls set_brake_torque()).", float),
    ("rail_vertical", WheelQuantity.RAIL_VERTICAL, "Rail displacement under the wheel, m.",
     float),
    ("rail_longitudinal", WheelQuantity.RAIL_LONGITUDINAL,
     "Rail axial displacement under the wheel, m.", float),
    ("irregularity", WheelQuantity.IRREGULARITY, "Irregularity under the wheel, m.", float),
    ("first_lock_time", WheelQuantity.FIRST_LOCK_TIME,
     "Time of the first lock, s; -1 if none.", float),
]
_WHEEL_NAMES = {name: key for name, key, _, _ in _WHEEL_QUANTITIES}
_WHEEL_CONV = {key: conv for _, key, _, conv in _WHEEL_QUANTITIES}
_MONITOR_NAMES = {m.name.lower(): m for m in MonitorQuantity}

_CAR_QUANTITIES = [
    ("chainage", CarQuantity.CHAINAGE, "Car body chainage, m.", float),
    ("speed", CarQuantity.SPEED, "Car body speed, m/s.", float),
    ("deceleration", CarQuantity.DECELERATION, "Car body deceleration, m/s^2.", float),
    ("pitch", CarQuantity.PITCH, "Car body pitch, rad, nose-up positive.", float),
    ("bounce", CarQuantity.BOUNCE, "Car body vertical displacement, m.", float),
    ("distance", CarQuantity.DISTANCE,
     "Car body travel since the train's brake application, m.", float),
    ("brake_delay", CarQuantity.BRAKE_DELAY, "The car's brake delay, s.", float),
    ("first_wheel", CarQuantity.FIRST_WHEEL,
     "Train-wide index of the car's first wheel (4 k for car k).", int),
    ("max_deceleration", CarQuantity.MAX_DECELERATION,
     "Largest car body deceleration so far, m/s^2.", float),
    ("offset", CarQuantity.OFFSET,
     "Body centre's chainage minus the leading car's at the start, m (<= 0).", float),
]
_CAR_NAMES = {name: key for name, key, _, _ in _CAR_QUANTITIES}
_CAR_CONV = {key: conv for _, key, _, conv in _CAR_QUANTITIES}

_COUPLER_QUANTITIES = [
    ("force", CouplerQuantity.FORCE, "Force, N, positive in tension."),
    ("elongation", CouplerQuantity.ELONGATION, "Elongation, m, positive in tension."),
    ("elongation_rate", CouplerQuantity.ELONGATION_RATE, "Rate of elongation, m/s."),
    ("spring_force", CouplerQuantity.SPRING_FORCE, "The spring's part of the force, N."),
    ("damper_force", CouplerQuantity.DAMPER_FORCE, "The damper's part of the force, N."),
    ("max_tension", CouplerQuantity.MAX_TENSION, "Largest force so far, N (>= 0)."),
    ("max_compression", CouplerQuantity.MAX_COMPRESSION,
     "Largest compressive force so far, N (>= 0)."),
    ("max_elongation", CouplerQuantity.MAX_ELONGATION, "Largest elongation so far, m."),
    ("min_elongation", CouplerQuantity.MIN_ELONGATION, "Smallest elongation so far, m."),
    ("elastic_energy", CouplerQuantity.ELASTIC_ENERGY, "Energy in the spring, J."),
    ("dissipated_energy", CouplerQuantity.DISSIPATED_ENERGY,
     "Work of the damper since the start, J."),
]
_COUPLER_NAMES = {name: key for name, key, _ in _COUPLER_QUANTITIES}


def _lookup(table, enum_cls, key, what):
    if isinstance(key, enum_cls):
        return key
    if isinstance(key, str) and key in table:
        return table[key]
    return resolve(enum_cls, key, what)


def _quantity_property(key, doc, conv):
    if conv is float:
        def fget(self):
            return self._get(key)
    elif conv is bool:
        def fget(self):
            return self._get(key) != 0.0
    else:
        def fget(self):
            return int(self._get(key))
    return property(fget, doc=doc)


def _option_property(key, doc):
    if key == Option.MAX_ITERATIONS:
        def fget(self):
            return int(self._get_option(key))
    else:
        def fget(self):
            return self._get_option(key)

    def fset(self, value):
        self._set_option(key, value)
    return property(fget, fset, doc=doc)


class Wheel:
    """A view of one wheel (0..3, front to rear; in a Train 0..4n-1,
    numbered through the train) of an Integrator: one attribute per wheel
    quantity.  The view keeps its integrator alive;
    once the integrator is closed, reading raises VtbClosedError."""

    __slots__ = ("integrator", "index")

    def __init__(self, integrator, index):
        self.integrator = integrator
        self.index = index

    def get(self, quantity):
        """A wheel quantity by name, WheelQuantity or int key."""
        return self.integrator.wheel(self.index, quantity)

    def values(self):
        """All wheel quantities as a dict."""
        return {name: self.integrator.wheel(self.index, key)
                for name, key, _, _ in _WHEEL_QUANTITIES}

    def __repr__(self):
        return "<vtbrake.Wheel %d of %r>" % (self.index, self.integrator)


def _wheel_property(key, doc, conv):
    if conv is float:
        def fget(self):
            return self.integrator._wheel(self.index, key)
    elif conv is bool:
        def fget(self):
            return self.integrator._wheel(self.index, key) != 0.0
    else:
        def fget(self):
            return int(self.integrator._wheel(self.index, key))
    return property(fget, doc=doc)


for _name, _key, _doc, _conv in _WHEEL_QUANTITIES:
    if _name != "target_torque":
        setattr(Wheel, _name, _wheel_property(_key, _doc, _conv))


def _target_get(self):
    return self.integrator._wheel(self.index, WheelQuantity.TARGET_TORQUE)


def _target_set(self, value):
    self.integrator.set_brake_torque(value, wheel=self.index)


Wheel.target_torque = property(_target_get, _target_set, doc=_WHEEL_QUANTITIES[17][2])
Wheel.QUANTITIES = tuple(_WHEEL_NAMES)


class Car:
    """A view of one car (0..n-1, front to rear) of a Train (or the one car
    of an Integrator): one attribute per car quantity (chainage, speed,
    deceleration, pitch, bounce, distance, brake_delay, first_wheel,
    max_deceleration, offset), its four wheels and its state.  The view
    keeps its integrator alive; once that is closed, reading raises
    VtbClosedError."""

    __slots__ = ("integrator", "index")

    def __init__(self, integrator, index):
        self.integrator = integrator
        self.index = index

    def get(self, quantity):
        """A car quantity by name, CarQuantity or int key."""
        return self.integrator.car(self.index, quantity)

    def values(self):
        """All car quantities as a dict."""
        return {name: self.integrator.car(self.index, key)
                for name, key, _, _ in _CAR_QUANTITIES}

    @property
    def wheels(self):
        """The car's four Wheel views (train-wide indices 4k .. 4k+3)."""
        first = NUM_WHEELS * self.index
        return tuple(Wheel(self.integrator, first + j) for j in range(NUM_WHEELS))

    def state(self):
        """(q, qd, qdd) of this car, as Integrator.car_state()."""
        return self.integrator.car_state(self.index)

    def __repr__(self):
        return "<vtbrake.Car %d of %r>" % (self.index, self.integrator)


def _car_property(key, doc, conv):
    if conv is int:
        def fget(self):
            return int(self.integrator._car(self.index, key))
    else:
        def fget(self):
            return self.integrator._car(self.index, key)
    return property(fget, doc=doc)


for _name, _key, _doc, _conv in _CAR_QUANTITIES:
    setattr(Car, _name, _car_property(_key, _doc, _conv))
Car.QUANTITIES = tuple(_CAR_NAMES)


def _status_of(rc):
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


_RECORD_RE = re.compile(r"^(wheel|monitor|car|coupler)(?:\[(\d+)\]|(\d+))?\.(\w+)$")


class Integrator(_Handle):
    """The coupled vehicle-track system and its Newmark-beta integrator.

    ``Integrator(vehicle=None, track=None, contact=None, *, torque=None,
    step_callback=None, iteration_callback=None, **options)``

    vehicle, track, contact  the components (defaults: Vehicle(), Track(),
        Contact()).  They are *copied* into the C integrator when it is
        created: afterwards the Python objects may be changed, reused or
        closed without touching the integrator (and the integrator keeps no
        reference to them).
    torque    target brake torque, N m, of every wheel (a number) or of each
        (a sequence of 4), see set_brake_torque().
    options   dt, beta, gamma, tolerance, max_iterations, stop_speed, speed
        (or initial_speed, m/s), brake_time, brake_rise, start_chainage.

    The run is prepared (matrices assembled and factored, static
    equilibrium found) by init() or by the first step; queries before that
    raise VtbStateError.  step(n) and run_until_stop(t_max) advance it.

    An Integrator is a train of one car: the train methods (n_cars, car(),
    cars, car_state(), set_car_brake_torque(), set_car_brake_delay()) work
    on it too.  Train is the integrator of several cars joined by couplers.
    """

    _free_name = "vtb_integrator_free"
    _errmsg_name = "vtb_integrator_errmsg"

    def __init__(self, vehicle=None, track=None, contact=None, *, torque=None,
                 step_callback=None, iteration_callback=None, **options):
        self._init_fields()
        made = []
        try:
            vehicle = _component(vehicle, Vehicle, made, "Integrator()")
            track = _component(track, Track, made, "Integrator()")
            contact = _component(contact, Contact, made, "Integrator()")
            self._adopt(_new_handle(L.vtb_integrator_create, "vtb_integrator_create",
                                    vehicle._h, track._h, contact._h))
            self._copied([vehicle], track, contact)
        finally:
            for obj in made:
                obj.close()
        self._configure("Integrator()", options, torque, step_callback, iteration_callback)

    def _init_fields(self):
        _Handle.__init__(self)
        self._busy = 0
        self._in_iteration = False
        self._cb_error = None
        self._step_fn = self._step_c = None
        self._iter_fn = self._iter_c = None
        self._retired = []  # thunks replaced while C may still be running them
        self._wall = 0.0
        self._n_cars = 1

    def _copied(self, vehicles, track, contact):
        """Keep what the integrator copied and cannot tell."""
        self._n_monitor = track.monitor_count
        self._track_kind = track.kind
        self._wheel_radii = tuple(v.rw for v in vehicles)
        self._wheel_radius = self._wheel_radii[0]
        self._law = contact.law
        if len(vehicles) > 1:
            n = c_int()
            s = L.vtb_integrator_car_count(self._h, byref(n))
            if s != 0:
                self._fail(s, "vtb_integrator_car_count")
            self._n_cars = n.value

    def _configure(self, who, options, torque, step_callback, iteration_callback,
                   brake_delay=None):
        try:
            for name, value in options.items():
                if name not in _OPTION_NAMES:
                    raise TypeError("%s got an unexpected keyword argument %r; "
                                    "options are: %s" % (who, name, ", ".join(_OPTION_NAMES)))
                self._set_option(_OPTION_NAMES[name], value)
            if torque is not None:
                self._set_torques(torque)
            if brake_delay is not None:
                if isinstance(brake_delay, (int, float)):
                    for k in range(self._n_cars):
                        self.set_car_brake_delay(k * float(brake_delay), car=k)
                else:
                    self.set_car_brake_delay(brake_delay)
            if step_callback is not None:
                self.set_step_callback(step_callback)
            if iteration_callback is not None:
                self.set_iteration_callback(iteration_callback)
        except BaseException:
            self.close()
            raise

    def _set_torques(self, torque):
        """The constructors' torque=: a number, 4 n (each wheel) or, in a
        train, n (each car) values."""
        if not isinstance(torque, (int, float)) and self._n_cars > 1:
            torque = list(torque)
            if len(torque) == self._n_cars:
                self.set_car_brake_torque(torque)
                return
            if len(torque) != NUM_WHEELS * self._n_cars:
                raise ValueError("torque: expected 1, %d (each car) or %d (each wheel) "
                                 "values, got %d" % (self._n_cars, NUM_WHEELS * self._n_cars,
                                                     len(torque)))
        self.set_brake_torque(torque)

    # -- lifetime ----------------------------------------------------------

    def close(self):
        """Free the C integrator and drop the callbacks.  Not allowed while
        it is stepping (from a callback or another thread): VtbStateError."""
        if self._busy:
            raise VtbStateError(Status.E_STATE,
                                "close() is not allowed while the integrator is stepping "
                                "(from one of its callbacks or from another thread)",
                                "Integrator.close")
        super().close()
        self._step_fn = self._step_c = None
        self._iter_fn = self._iter_c = None
        self._cb_error = None

    # -- options -----------------------------------------------------------

    def _get_option(self, key):
        v = c_double()
        s = L.vtb_integrator_get_option(self._h, key, byref(v))
        if s != 0:
            self._fail(s, "vtb_integrator_get_option", "unknown integrator option %d" % key)
        return v.value

    def _set_option(self, key, value):
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise TypeError("option %s must be a number, got %r"
                            % (resolve(Option, key, "option").name.lower(), value)) from None
        s = L.vtb_integrator_set_option(self._h, key, value)
        if s != 0:
            self._fail(s, "vtb_integrator_set_option")

    def get_option(self, option):
        """An option by name ("dt", "speed", ...), Option or int key."""
        return self._get_option(_lookup(_OPTION_NAMES, Option, option, "option"))

    def set_option(self, option, value):
        """Set an option by name, Option or int key.  dt, beta, gamma, speed
        and start_chainage only before the run is prepared (VtbStateError
        afterwards; reset() returns there)."""
        self._set_option(_lookup(_OPTION_NAMES, Option, option, "option"), value)

    def option_bounds(self, option):
        """(min, max): the values set_option accepts for an option, both
        ends included (an option without an upper limit reports the
        largest float); whole numbers only for max_iterations."""
        key = _lookup(_OPTION_NAMES, Option, option, "option")
        lo, hi = c_double(), c_double()
        s = L.vtb_integrator_option_bounds(self._h, key, byref(lo), byref(hi))
        if s != 0:
            self._fail(s, "vtb_integrator_option_bounds")
        return lo.value, hi.value

    def options(self):
        """All options as a dict {name: value}."""
        return {name: getattr(self, name) for name, _, _ in _OPTIONS}

    # -- the brake system: speed holding, WSP, brake heat (1.1) -------------

    def set_brake(self, key, value):
        """Set a brake-system parameter by name ("hold_speed", "wsp",
        "heat_ambient", ...: the lower-case BrakeKey names), BrakeKey or int
        key.  SI units, temperatures in kelvin (vtbrake.h lists defaults and
        sources).  The hold_ and wsp_ keys can change at any time, also from
        the step callback; the heat_ keys only before the run is prepared
        (VtbStateError afterwards)."""
        key = resolve(BrakeKey, key, "brake key")
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise TypeError("brake key %s must be a number, got %r"
                            % (getattr(key, "name", str(key)).lower(), value)) from None
        s = L.vtb_integrator_set_brake(self._h, key, value)
        if s != 0:
            self._fail(s, "vtb_integrator_set_brake")

    def update_brake(self, **params):
        """set_brake() for each keyword, in order: it.update_brake(hold_speed=55.6,
        wsp=1, heat=1)."""
        for name, value in params.items():
            self.set_brake(name, value)

    def get_brake(self, key):
        """A brake-system parameter (name, BrakeKey or int key)."""
        key = resolve(BrakeKey, key, "brake key")
        v = c_double()
        s = L.vtb_integrator_get_brake(self._h, key, byref(v))
        if s != 0:
            self._fail(s, "vtb_integrator_get_brake")
        return v.value

    def brake_bounds(self, key):
        """(min, max): the values set_brake accepts for a key, both ends
        included; whole numbers only for the on/off keys and heat_discs."""
        key = resolve(BrakeKey, key, "brake key")
        lo, hi = c_double(), c_double()
        s = L.vtb_integrator_brake_bounds(self._h, key, byref(lo), byref(hi))
        if s != 0:
            self._fail(s, "vtb_integrator_brake_bounds")
        return lo.value, hi.value

    def brake_parameters(self):
        """Every brake-system parameter as a dict {name: value}."""
        return {k.name.lower(): self.get_brake(k) for k in BrakeKey}

    def wheel_brake(self, k, quantity):
        """A per-wheel brake quantity (name, WheelBrakeQuantity or int key)
        of wheel k: demand, wsp_factor, wsp_state, wsp_dumps, wsp_dump_time,
        wsp_locked_out, fade, disc_temperature (K), disc_temperature_max,
        brake_energy (J), mean_torque (N m), heat_input, heat_stored,
        heat_convected, heat_radiated (J), convection (W/(m^2 K)),
        heat_capacity (J/K).  The disc and heat ones need heat on
        (VtbStateError otherwise)."""
        key = resolve(WheelBrakeQuantity, quantity, "wheel brake quantity")
        v = c_double()
        s = L.vtb_integrator_get_wheel_brake(self._h, operator.index(k), key, byref(v))
        if s != 0:
            self._fail(s, "vtb_integrator_get_wheel_brake")
        return v.value

    def wheel_brake_values(self, quantity):
        """A per-wheel brake quantity of every wheel, as a list."""
        return [self.wheel_brake(k, quantity) for k in range(NUM_WHEELS * self._n_cars)]

    def car_brake(self, k, quantity):
        """A quantity of car k's speed-holding controller (name,
        CarBrakeQuantity or int key): hold_active, hold_error (m/s),
        hold_settled, hold_settle_time (s, -1 if not), hold_error_max (m/s,
        since settling), hold_torque, hold_feedforward, hold_integral (N m
        per wheel), grade_force (N)."""
        key = resolve(CarBrakeQuantity, quantity, "car brake quantity")
        v = c_double()
        s = L.vtb_integrator_get_car_brake(self._h, operator.index(k), key, byref(v))
        if s != 0:
            self._fail(s, "vtb_integrator_get_car_brake")
        return v.value

    def _brake_summary(self):
        """The brake system's part of summary(), as vtbrake-run prints it:
        only the parts that are on."""
        if "vtb_integrator_get_brake" in L.missing:  # a 1.0 library
            return {}
        hold = self.get_brake(BrakeKey.HOLD_SPEED) > 0.0
        wsp = self.get_brake(BrakeKey.WSP) != 0.0
        heat = self.get_brake(BrakeKey.HEAT) != 0.0
        out = {}
        if not (hold or wsp or heat):
            return out
        if hold:
            cars = range(self._n_cars)
            settled = all(self.car_brake(c, "hold_settled") != 0.0 for c in cars)
            out["held_speed_kmh"] = 3.6 * self.get_brake(BrakeKey.HOLD_SPEED)
            out["held_speed_error_max_kmh"] = (
                3.6 * max(self.car_brake(c, "hold_error_max") for c in cars) if settled else None)
            out["hold_settled_s"] = (
                max(self.car_brake(c, "hold_settle_time") for c in cars) if settled else None)
        wheels = []
        for k in range(NUM_WHEELS * self._n_cars):
            w = {"wheel": k + 1, "mean_torque_Nm": self.wheel_brake(k, "mean_torque"),
                 "brake_energy_J": self.wheel_brake(k, "brake_energy")}
            if heat:
                w["disc_temperature_max_C"] = self.wheel_brake(k, "disc_temperature_max") - 273.15
                w["disc_temperature_C"] = self.wheel_brake(k, "disc_temperature") - 273.15
            if wsp:
                w["wsp_dumps"] = int(self.wheel_brake(k, "wsp_dumps"))
                w["wsp_dump_time_s"] = self.wheel_brake(k, "wsp_dump_time")
            wheels.append(w)
        out["wheel_brakes"] = wheels
        return out

    def set_brake_torque(self, torque, wheel=None):
        """Target brake torque, N m (>= 0).  ``set_brake_torque(7e3)``: all
        four wheels (in a train: every wheel); ``set_brake_torque(7e3,
        wheel=2)``: wheel 2 (in a train 0..4n-1, numbered through the
        train); ``set_brake_torque([t0, t1, t2, t3])``: each (4 n values in
        a train).  Takes effect from the next step (ramped by brake_time /
        brake_rise and the car's brake delay); may be called from the step
        callback.  Ignored by the rigid contact law."""
        if wheel is None and not isinstance(torque, (int, float)):
            values = list(torque)
            n = NUM_WHEELS * self._n_cars
            if len(values) != n:
                raise ValueError("set_brake_torque: expected %d torques, got %d"
                                 % (n, len(values)))
            for k, t in enumerate(values):
                self.set_brake_torque(t, k)
            return
        w = ALL_WHEELS if wheel is None else operator.index(wheel)
        s = L.vtb_integrator_set_brake_torque(self._h, w, float(torque))
        if s != 0:
            self._fail(s, "vtb_integrator_set_brake_torque")

    def _per_car(self, values, fn, name):
        """Apply fn(car, value) for a number (every car) or n values."""
        if isinstance(values, (int, float)):
            fn(ALL_CARS, values)
            return
        values = list(values)
        if len(values) != self._n_cars:
            raise ValueError("%s: expected %d values (one a car), got %d"
                             % (name, self._n_cars, len(values)))
        for k, v in enumerate(values):
            fn(k, v)

    def set_car_brake_torque(self, torque, car=None):
        """Target brake torque, N m (>= 0), of each wheel of a car:
        ``set_car_brake_torque(7e3, car=0)``: car 0's four wheels;
        ``set_car_brake_torque(7e3)``: every car; ``set_car_brake_torque([7e3,
        0.0])``: each car.  As set_brake_torque() otherwise."""
        if car is None:
            self._per_car(torque, self._car_torque, "set_car_brake_torque")
        else:
            self._car_torque(operator.index(car), torque)

    def _car_torque(self, car, torque):
        s = L.vtb_integrator_set_car_brake_torque(self._h, car, float(torque))
        if s != 0:
            self._fail(s, "vtb_integrator_set_car_brake_torque")

    def set_car_brake_delay(self, delay, car=None):
        """Brake delay of a car, s in [0, 1e4]: its brakes apply at
        brake_time + delay (and rise over brake_rise from there).
        ``set_car_brake_delay(0.5, car=1)``: car 1; ``set_car_brake_delay(d)``:
        every car the same; ``set_car_brake_delay([0, 0.5, 1.0])``: each.
        (The constructor's ``brake_delay=d`` gives car k the delay k d.)
        Distances still count from brake_time.  Only before the run is
        prepared (VtbStateError afterwards; reset() returns there)."""
        if car is None:
            self._per_car(delay, self._car_delay, "set_car_brake_delay")
        else:
            self._car_delay(operator.index(car), delay)

    def _car_delay(self, car, delay):
        s = L.vtb_integrator_set_car_brake_delay(self._h, car, float(delay))
        if s != 0:
            self._fail(s, "vtb_integrator_set_car_brake_delay")

    # -- running -----------------------------------------------------------

    def _refuse_in_iteration(self, what):
        if self._in_iteration:
            raise VtbStateError(Status.E_STATE,
                                "%s is not allowed inside the iteration callback" % what,
                                "Integrator." + what)

    def _raw_steps(self):
        v = c_double()
        if L.vtb_integrator_get(self._h, Quantity.STEPS, byref(v)) != 0:
            return 0
        return int(v.value)

    def _run(self, fn, name, arg):
        self._refuse_in_iteration(name)
        self._cb_error = None
        self._busy += 1
        t0 = _time.perf_counter()
        try:
            s = fn(self._h, arg) if arg is not None else fn(self._h)
        finally:
            self._wall += _time.perf_counter() - t0
            self._busy -= 1
            if not self._busy:
                self._retired.clear()
        if s != 0:
            exc, self._cb_error = self._cb_error, None
            if s == _E_CALLBACK and exc is not None:
                if isinstance(exc, StopRun):
                    return
                if hasattr(exc, "add_note"):
                    exc.add_note("(raised in a vtbrake callback; re-raised by Integrator.%s, "
                                 "the integrator is left at its last completed step)"
                                 % name)
                raise exc
            self._fail(s, "vtb_integrator_" + name)

    def init(self):
        """Validate the composition and prepare the run (called implicitly by
        the first step; again: no-op).  Returns self."""
        self._run(L.vtb_integrator_init, "init", None)
        return self

    def reset(self):
        """Return to the unprepared initial state, keeping options, torques
        and callbacks; clears a failed state.  Returns self."""
        self._refuse_in_iteration("reset")
        s = L.vtb_integrator_reset(self._h)
        if s != 0:
            self._fail(s, "vtb_integrator_reset")
        self._wall = 0.0
        return self

    def step(self, n=1):
        """Advance up to n steps; returns the number taken (fewer when the
        vehicle stops, or a callback raised StopRun).  A Python exception
        raised in a callback is re-raised here."""
        n = operator.index(n)
        before = self._raw_steps()
        self._run(L.vtb_integrator_step, "step", n)
        return self._raw_steps() - before

    def run_until_stop(self, t_max=60.0):
        """Step until the vehicle stops or the simulated time reaches t_max
        (s).  Returns self.stopped."""
        self._run(L.vtb_integrator_run_until_stop, "run_until_stop", float(t_max))
        return self.stopped

    # -- callbacks ---------------------------------------------------------

    def set_step_callback(self, fn):
        """Call ``fn(integrator)`` before every step (None removes it).

        fn may read the integrator and call set_brake_torque(), e.g. for
        wheel slide protection; it must not step.  Return None (or 0/False)
        to go on; raise StopRun to end stepping without an error; a non-zero
        return ends it with VtbCallbackError; any other exception ends it
        and is re-raised by step()/run_until_stop().  The state is then that
        of the last completed step.  Runs on the thread that steps, with
        the GIL held.
        """
        if fn is None:
            cfn = STEP_CALLBACK()  # NULL
        else:
            if not callable(fn):
                raise TypeError("set_step_callback: %r is not callable" % (fn,))
            ref = weakref.ref(self)

            def trampoline(_handle, _user):
                it = ref()
                if it is None:
                    return -1
                try:
                    return _status_of(fn(it))
                except BaseException as e:  # must not unwind through C
                    it._cb_error = e
                    return -1

            cfn = STEP_CALLBACK(trampoline)
        s = L.vtb_integrator_set_callback(self._h, cfn, None)
        if s != 0:
            self._fail(s, "vtb_integrator_set_callback")
        # Keep the ctypes thunk alive as long as C holds it -- and, when it
        # is replaced from inside a callback, until the step returns.
        if self._busy and self._step_c is not None:
            self._retired.append(self._step_c)
        self._step_fn, self._step_c = fn, (cfn if fn is not None else None)

    @property
    def step_callback(self):
        """The Python step callback, or None."""
        return self._step_fn

    def set_iteration_callback(self, fn):
        """Call ``fn(integrator, iteration)`` after each vehicle/track
        iteration of a step (iteration = 1, 2, ...; None removes it), for
        strong coupling with a host structure: read supports(), solve the
        structure, set_support_motion(), and return True (or 1) to ask for
        another iteration, None/False/0 when satisfied; a negative int
        aborts the step with VtbCallbackError; StopRun ends stepping without
        an error; any other exception is re-raised by step().  Not called
        on the rigid track.  Stepping or reset() inside it is refused.
        """
        if fn is None:
            cfn = ITERATION_CALLBACK()  # NULL
        else:
            if not callable(fn):
                raise TypeError("set_iteration_callback: %r is not callable" % (fn,))
            ref = weakref.ref(self)

            def trampoline(_handle, iteration, _user):
                it = ref()
                if it is None:
                    return -1
                it._in_iteration = True
                try:
                    return _status_of(fn(it, iteration))
                except BaseException as e:
                    it._cb_error = e
                    return -1
                finally:
                    it._in_iteration = False

            cfn = ITERATION_CALLBACK(trampoline)
        s = L.vtb_integrator_set_iteration_callback(self._h, cfn, None)
        if s != 0:
            self._fail(s, "vtb_integrator_set_iteration_callback")
        if self._busy and self._iter_c is not None:
            self._retired.append(self._iter_c)
        self._iter_fn, self._iter_c = fn, (cfn if fn is not None else None)

    @property
    def iteration_callback(self):
        """The Python iteration callback, or None."""
        return self._iter_fn

    # -- queries -----------------------------------------------------------

    def _get(self, key):
        v = c_double()
        s = L.vtb_integrator_get(self._h, key, byref(v))
        if s != 0:
            self._fail(s, "vtb_integrator_get")
        return v.value

    def get(self, quantity):
        """A scalar quantity by name ("speed", "energy_kinetic", ...),
        Quantity or int key, as a float."""
        return self._get(_lookup(_QUANTITY_NAMES, Quantity, quantity, "quantity"))

    def energy(self):
        """The energy account, J, as a dict: kinetic, potential, elastic,
        brake_work, suspension_damping, track_damping, creep_dissipation,
        creep_work_on_rail, profile_work, residual, initial_kinetic,
        base_work, and (libvtbrake 1.1) coupler_damping, 0 for one car.
        In a train, the whole train's."""
        return {name: self._get(key) for name, key in _ENERGY if _known(key)}

    def _wheel(self, k, key):
        v = c_double()
        s = L.vtb_integrator_get_wheel(self._h, k, key, byref(v))
        if s != 0:
            self._fail(s, "vtb_integrator_get_wheel")
        return v.value

    def wheel(self, k, quantity):
        """Quantity (name, WheelQuantity or int key) of wheel k (0..3; in a
        train 0..4n-1, numbered through the train), as a float (LOCKED is
        0.0/1.0)."""
        return self._wheel(operator.index(k),
                           _lookup(_WHEEL_NAMES, WheelQuantity, quantity, "wheel quantity"))

    def wheel_values(self, quantity):
        """A wheel quantity of every wheel (4, or 4 n in a train), as a list
        of floats."""
        key = _lookup(_WHEEL_NAMES, WheelQuantity, quantity, "wheel quantity")
        w = self._wheel
        return [w(k, key) for k in range(NUM_WHEELS * self._n_cars)]

    @property
    def wheels(self):
        """A tuple of Wheel views, front to rear (four, or 4 n in a train)."""
        if self._h is None:
            raise VtbClosedError(Status.E_NULL, "Integrator is closed", "Integrator.wheels")
        return tuple(Wheel(self, k) for k in range(NUM_WHEELS * self._n_cars))

    @property
    def wheel_radius(self):
        """Rolling radius Rw of the vehicle the integrator was created from
        (in a train, the leading car's), m."""
        return self._wheel_radius

    @property
    def wheel_radii(self):
        """The rolling radius Rw of each car, front to rear (one for an
        Integrator), m."""
        return self._wheel_radii

    # -- cars and couplers -------------------------------------------------

    @property
    def n_cars(self):
        """Number of cars (1 for an Integrator)."""
        return self._n_cars

    @property
    def n_couplers(self):
        """Number of couplers, n_cars - 1."""
        return self._n_cars - 1

    @property
    def n_wheels(self):
        """Number of wheels, 4 n_cars."""
        return NUM_WHEELS * self._n_cars

    def _car(self, k, key):
        v = c_double()
        s = L.vtb_integrator_get_car(self._h, k, key, byref(v))
        if s != 0:
            self._fail(s, "vtb_integrator_get_car")
        return v.value

    def car(self, k, quantity):
        """A per-car quantity (name, CarQuantity or int key) of car k (0..n-1,
        front to rear): chainage, speed, deceleration, pitch, bounce,
        distance, brake_delay, first_wheel, max_deceleration, offset.  A
        float (first_wheel an int).  Needs the run prepared."""
        key = _lookup(_CAR_NAMES, CarQuantity, quantity, "car quantity")
        v = self._car(operator.index(k), key)
        return int(v) if _CAR_CONV.get(key) is int else v

    def car_values(self, quantity):
        """A car quantity of every car, front to rear, as a list."""
        key = _lookup(_CAR_NAMES, CarQuantity, quantity, "car quantity")
        conv = _CAR_CONV.get(key, float)
        return [conv(self._car(k, key)) for k in range(self._n_cars)]

    @property
    def cars(self):
        """A tuple of Car views, front to rear (one for an Integrator)."""
        if self._h is None:
            raise VtbClosedError(Status.E_NULL, "Integrator is closed", "Integrator.cars")
        return tuple(Car(self, k) for k in range(self._n_cars))

    def _coupler(self, k, key):
        v = c_double()
        s = L.vtb_integrator_get_coupler(self._h, k, key, byref(v))
        if s != 0:
            self._fail(s, "vtb_integrator_get_coupler")
        return v.value

    def coupler(self, k, quantity):
        """A per-coupler quantity (name, CouplerQuantity or int key) of
        coupler k (0..n-2; coupler k joins car k and car k + 1): force,
        elongation (both positive in tension), elongation_rate,
        spring_force, damper_force, max_tension, max_compression,
        max_elongation, min_elongation, elastic_energy, dissipated_energy.
        N, m, J.  VtbRangeError for a train of one."""
        return self._coupler(operator.index(k), _lookup(_COUPLER_NAMES, CouplerQuantity,
                                                        quantity, "coupler quantity"))

    def coupler_values(self, quantity):
        """A coupler quantity of every coupler, front to rear, as a list
        (empty for one car)."""
        key = _lookup(_COUPLER_NAMES, CouplerQuantity, quantity, "coupler quantity")
        return [self._coupler(k, key) for k in range(self._n_cars - 1)]

    def car_state(self, k):
        """(q, qd, qdd): the 21 displacements, velocities and accelerations
        of car k (numpy arrays, or lists), as state() gives the leading
        car's."""
        bufs = [_arrays.OutArray(NUM_DOF) for _ in range(3)]
        s = L.vtb_integrator_get_car_state(self._h, operator.index(k), bufs[0].ptr,
                                           bufs[1].ptr, bufs[2].ptr)
        if s != 0:
            self._fail(s, "vtb_integrator_get_car_state")
        return tuple(b.result() for b in bufs)

    @property
    def monitor_count(self):
        """Number of rail monitor points (those of the track at creation)."""
        return self._n_monitor

    @property
    def track_kind(self):
        """Kind of the track the integrator was created from."""
        return self._track_kind

    @property
    def contact_law(self):
        """Longitudinal contact law of the contact it was created from."""
        return self._law

    def monitor(self, index, quantity="vertical_displacement"):
        """A rail response (name, MonitorQuantity or int key) at monitor
        point index: vertical/longitudinal displacement (m), velocity
        (m/s), acceleration (m/s^2), or chainage (m)."""
        key = _lookup(_MONITOR_NAMES, MonitorQuantity, quantity, "monitor quantity")
        v = c_double()
        s = L.vtb_integrator_get_monitor(self._h, operator.index(index), key, byref(v))
        if s != 0:
            self._fail(s, "vtb_integrator_get_monitor")
        return v.value

    def monitor_values(self, quantity="vertical_displacement"):
        """A rail response at every monitor point, as a list."""
        return [self.monitor(i, quantity) for i in range(self._n_monitor)]

    def state(self):
        """(q, qd, qdd): the 21 vehicle displacements, velocities and
        accelerations (numpy arrays, or lists), DOF order of Vehicle; in a
        train the leading car's (car_state(k) for the others)."""
        bufs = [_arrays.OutArray(NUM_DOF) for _ in range(3)]
        s = L.vtb_integrator_get_state(self._h, bufs[0].ptr, bufs[1].ptr, bufs[2].ptr)
        if s != 0:
            self._fail(s, "vtb_integrator_get_state")
        return tuple(b.result() for b in bufs)

    @property
    def support_count(self):
        """Number of rail supports (0 on the rigid track); known from the
        track, so also before init (since 1.2)."""
        n = c_int()
        s = L.vtb_integrator_support_count(self._h, byref(n))
        if s != 0:
            self._fail(s, "vtb_integrator_support_count")
        return n.value

    def supports(self):
        """(chainage, force_vertical, force_longitudinal) of every support:
        m, N (positive pushing down on the base), N (positive pushing the
        base forward); numpy arrays, or lists.  Inside the iteration
        callback, the forces of the current iterate."""
        n = self.support_count
        bufs = [_arrays.OutArray(n) for _ in range(3)]
        s = L.vtb_integrator_get_supports(self._h, n, bufs[0].ptr, bufs[1].ptr, bufs[2].ptr)
        if s != 0:
            self._fail(s, "vtb_integrator_get_supports")
        return tuple(b.result() for b in bufs)

    def support_range(self, first, n, forces=True):
        """(chainage, force_vertical, force_longitudinal) of supports
        first .. first+n-1 only (wrapping round the ring; past the end of
        the long track is an error), as supports() gives them, at O(n)
        cost.  forces=False reads the chainages alone, which works before
        init (the forces are then None).  Since 1.2."""
        first, n = operator.index(first), operator.index(n)
        bufs = [_arrays.OutArray(max(n, 0)) for _ in range(3 if forces else 1)]
        ptrs = [b.ptr for b in bufs] + [None] * (3 - len(bufs))
        s = L.vtb_integrator_get_support_range(self._h, first, n, *ptrs)
        if s != 0:
            self._fail(s, "vtb_integrator_get_support_range")
        out = [b.result() for b in bufs]
        return tuple(out + [None] * (3 - len(out)))

    def support_resultant(self, first, n, x_ref=0.0):
        """(force_vertical, force_longitudinal, moment) of supports
        first .. first+n-1: N (sum, positive down on the base), N (sum,
        positive forward), N m (sum of fv (x_s - x_ref), positive turning
        the structure nose-down; the longitudinal forces act at the level
        of the pad bases and add nothing).  Since 1.2."""
        fv, fl, m = c_double(), c_double(), c_double()
        s = L.vtb_integrator_get_support_resultant(self._h, operator.index(first),
                                                   operator.index(n), float(x_ref),
                                                   byref(fv), byref(fl), byref(m))
        if s != 0:
            self._fail(s, "vtb_integrator_get_support_resultant")
        return fv.value, fl.value, m.value

    def update_support_motion(self, first, z=None, zd=None, x=None, xd=None, n=None):
        """As set_support_motion() for supports first .. first+n-1 only,
        leaving every other support's base motion as it was (several
        structures under one track).  n is the arrays' length (give it
        when all four are None, meaning zeros).  Before init it sets the
        start's motion, which init's static equilibrium sits on.
        Since 1.2."""
        arrays, keep, n = self._motion_arrays(z, zd, x, xd, n, "update_support_motion")
        s = L.vtb_integrator_update_support_motion(self._h, operator.index(first), n,
                                                   *arrays)
        if s != 0:
            self._fail(s, "vtb_integrator_update_support_motion")

    def advance(self, n=1):
        """Advance up to n steps (vtb_integrator_advance); returns the
        number of steps this call completed, 0 on a stopped integrator.
        Since 1.2 (step() counts the same from VTB_Q_STEPS)."""
        taken = c_int64(0)
        self._run(lambda h, m: L.vtb_integrator_advance(h, m, byref(taken)), "advance",
                  operator.index(n))
        return int(taken.value)

    @staticmethod
    def _motion_arrays(z, zd, x, xd, n, fn):
        arrays, keep = [], []
        for name, values in (("z", z), ("zd", zd), ("x", x), ("xd", xd)):
            if values is None:
                arrays.append(None)
                continue
            m, ptr, k = _arrays.as_c_array(values, name)
            if n is not None and m != n:
                raise ValueError("%s: %s has %d values, expected %d" % (fn, name, m, n))
            n = m
            arrays.append(ptr)
            keep.append(k)
        return arrays, keep, operator.index(n or 0)

    def set_support_motion(self, z=None, zd=None, x=None, xd=None, first=0):
        """Prescribe the base motion (values at the end of the next step) of
        supports first .. first+n-1: vertical displacement z and velocity
        zd, longitudinal x and xd (m, m/s; sequences of one length n, None
        meaning zeros).  Every other support is fixed ground; all None fixes
        them all.  Before init (since 1.2) it sets the start's motion, which
        init's static equilibrium sits on; it does not prepare the run."""
        arrays, keep, n = [], [], None
        for name, values in (("z", z), ("zd", zd), ("x", x), ("xd", xd)):
            if values is None:
                arrays.append(None)
                continue
            m, ptr, k = _arrays.as_c_array(values, name)
            if n is not None and m != n:
                raise ValueError("set_support_motion: %s has %d values, expected %d"
                                 % (name, m, n))
            n = m
            arrays.append(ptr)
            keep.append(k)
        s = L.vtb_integrator_set_support_motion(self._h, operator.index(first), n or 0,
                                                *arrays)
        if s != 0:
            self._fail(s, "vtb_integrator_set_support_motion")

    def summary(self):
        """The run's results as a dict with the keys of the vtbrake-run
        JSON: braking_distance_m, braking_time_s, stopped,
        mean_deceleration_ms2, time_s, distance_m, wheels (a list of 4
        dicts: wheel (1..4), locked_time_s, lock_events, release_events,
        max_creepage, max_vertical_force_N, max_longitudinal_force_N,
        frictional_work_J), energy_residual_rel, steps, mean_iterations,
        wall_time_s (time spent stepping since creation or reset).

        For a train of n > 1 cars also (as vtbrake-run --cars n): "cars"
        (n, before "wheels"); 4 n wheels numbered 1..4n through the train,
        each with its "car" (1..n) after "wheel"; and "couplers" (after
        "wheels"), n - 1 dicts: coupler (1..n-1), max_tension_N,
        max_compression_N, max_elongation_m, min_elongation_m,
        dissipated_energy_J; and "car_summary", n dicts: car (1..n),
        distance_m (travel since the brake application), max_deceleration_ms2.
        The distances, times and decelerations are
        the leading car's, the energy the whole train's.  A train of one
        gives exactly the single car's summary."""
        g = self._get
        train = self._n_cars > 1
        wheels = []
        for k in range(NUM_WHEELS * self._n_cars):
            w = self._wheel
            wheels.append({"wheel": k + 1})
            if train:
                wheels[-1]["car"] = k // NUM_WHEELS + 1
            wheels[-1].update({
                "locked_time_s": w(k, WheelQuantity.LOCKED_TIME),
                "lock_events": int(w(k, WheelQuantity.LOCK_EVENTS)),
                "release_events": int(w(k, WheelQuantity.RELEASE_EVENTS)),
                "max_creepage": w(k, WheelQuantity.MAX_CREEPAGE),
                "max_vertical_force_N": w(k, WheelQuantity.MAX_VERTICAL_FORCE),
                "max_longitudinal_force_N": w(k, WheelQuantity.MAX_CREEP_FORCE),
                "frictional_work_J": w(k, WheelQuantity.FRICTIONAL_WORK),
            })
        residual = g(Quantity.ENERGY_RESIDUAL)
        kinetic0 = g(Quantity.ENERGY_INITIAL_KINETIC)
        out = {
            "braking_distance_m": g(Quantity.BRAKING_DISTANCE),
            "braking_time_s": g(Quantity.BRAKING_TIME),
            "stopped": g(Quantity.STOPPED) != 0.0,
            "mean_deceleration_ms2": g(Quantity.MEAN_DECELERATION),
            "time_s": g(Quantity.TIME),
            "distance_m": g(Quantity.DISTANCE),
        }
        if train:
            out["cars"] = self._n_cars
        out["wheels"] = wheels
        if train:
            c = self._coupler
            out["couplers"] = [{
                "coupler": k + 1,
                "max_tension_N": c(k, CouplerQuantity.MAX_TENSION),
                "max_compression_N": c(k, CouplerQuantity.MAX_COMPRESSION),
                "max_elongation_m": c(k, CouplerQuantity.MAX_ELONGATION),
                "min_elongation_m": c(k, CouplerQuantity.MIN_ELONGATION),
                "dissipated_energy_J": c(k, CouplerQuantity.DISSIPATED_ENERGY),
            } for k in range(self._n_cars - 1)]
            out["car_summary"] = [{
                "car": k + 1,
                "distance_m": self.car(k, CarQuantity.DISTANCE),
                "max_deceleration_ms2": self.car(k, CarQuantity.MAX_DECELERATION),
            } for k in range(self._n_cars)]
        out.update(self._brake_summary())  # only with a part of the brake system on
        out.update({
            "energy_residual_rel": residual / kinetic0 if kinetic0 > 0 else 0.0,
            "steps": int(g(Quantity.STEPS)),
            "mean_iterations": g(Quantity.MEAN_ITERATIONS),
            "wall_time_s": self._wall,
        })
        return out

    def _reader(self, spec):
        """(label, read(), per-row width or None) for one history spec."""
        if callable(spec):
            return getattr(spec, "__name__", repr(spec)), (lambda: spec(self)), None
        if not isinstance(spec, str):
            raise TypeError("history: a quantity is a name or a callable, got %r" % (spec,))
        if spec in ("q", "qd", "qdd"):
            i = ("q", "qd", "qdd").index(spec)
            return spec, (lambda: list(self.state()[i])), NUM_DOF
        m = _RECORD_RE.match(spec)
        if m is None:
            key = _lookup(_QUANTITY_NAMES, Quantity, spec, "quantity")
            return spec, (lambda: self._get(key)), None
        group, i1, i2, name = m.groups()
        index = i1 if i1 is not None else i2
        if group in ("wheel", "car", "coupler"):
            if group == "wheel":
                key = _lookup(_WHEEL_NAMES, WheelQuantity, name, "wheel quantity")
                get, count = self._wheel, NUM_WHEELS * self._n_cars
            elif group == "car":
                key = _lookup(_CAR_NAMES, CarQuantity, name, "car quantity")
                get, count = self._car, self._n_cars
            else:
                key = _lookup(_COUPLER_NAMES, CouplerQuantity, name, "coupler quantity")
                get, count = self._coupler, self._n_cars - 1
            if index is None:
                return spec, (lambda: [get(k, key) for k in range(count)]), count
            k = int(index)
            return spec, (lambda: get(k, key)), None
        key = _lookup(_MONITOR_NAMES, MonitorQuantity, name, "monitor quantity")
        if index is None:
            return spec, (lambda: self.monitor_values(key)), self._n_monitor
        j = int(index)
        return spec, (lambda: self.monitor(j, key)), None

    def history(self, quantities=("speed", "distance"), interval=1e-3, t_max=60.0):
        """Step until the vehicle stops or the time reaches t_max (s),
        recording quantities every ``interval`` seconds of simulated time
        (rounded to whole steps), from the current state on.

        quantities: names of scalar quantities ("speed", "distance",
        "energy_kinetic", ...); "wheel.<q>" for all four wheels (one row of
        4 a sample; 4 n in a train), "wheel[k].<q>" (or "wheelk.<q>") for
        wheel k; the same with "monitor" for the rail monitor points, "car"
        for the cars (car quantities) and "coupler" for the couplers; "q",
        "qd", "qdd" for the vehicle (the leading car's) state; or callables
        f(integrator).

        Returns a dict {name: array} (numpy arrays, 2-D for the multi-column
        ones; lists without numpy), always including "time", and for a
        train of n > 1 cars "coupler_force" and "coupler_elongation" (N and
        m, positive in tension; shape (samples, n - 1)).
        """
        self.init()
        readers = [self._reader(q) for q in quantities]
        if not any(label == "time" for label, _, _ in readers):
            readers.insert(0, self._reader("time"))
        if self._n_cars > 1:
            have = {label for label, _, _ in readers}
            for label, spec in (("coupler_force", "coupler.force"),
                                ("coupler_elongation", "coupler.elongation")):
                if label not in have:
                    readers.append((label,) + self._reader(spec)[1:])
        dt = self.dt
        every = max(1, int(round(float(interval) / dt)))
        rows = {label: [] for label, _, _ in readers}

        def record():
            for label, read, _ in readers:
                rows[label].append(read())

        record()
        t_max = float(t_max)
        while not self.stopped:
            t = self.time
            left = int(round((t_max - t) / dt))
            if left <= 0:
                break
            if self.step(min(every, left)) == 0:
                break
            record()
        return {label: _arrays.to_array(v) for label, v in rows.items()}

    def _repr_extra(self):
        try:
            return " t=%.4f s v=%.3f m/s" % (self._get(Quantity.TIME), self._get(Quantity.SPEED))
        except Exception:
            return " (not prepared)"


for _name, _key, _doc, _conv in _QUANTITIES:
    setattr(Integrator, _name, _quantity_property(_key, _doc, _conv))
for _name, _key, _doc in _OPTIONS:
    setattr(Integrator, _name, _option_property(_key, _doc))
Integrator.QUANTITIES = tuple(name for name, _, _, _ in _QUANTITIES)
Integrator.OPTIONS = tuple(name for name, _, _ in _OPTIONS)
del _name, _key, _doc, _conv


# ---------------------------------------------------------------------------
# Train
# ---------------------------------------------------------------------------

class Train(Integrator):
    """The integrator of a train (libvtbrake 1.1): n cars, front to rear,
    joined by n - 1 couplers, all on one track with one contact law.

    ``Train(cars, track=None, contact=None, couplers=None, *, torque=None,
    brake_delay=None, step_callback=None, iteration_callback=None,
    **options)``

    cars      a sequence of Vehicle (cars[0] leading; cars may differ), or an
              int n for n default Vehicles.  1..MAX_CARS (64).  Car k + 1's
              body centre starts (L_k + L_(k+1)) / 2 behind car k's, L the
              cars' Vehicle.length; start_chainage places the leading car.
    couplers  None (the library's default coupler everywhere), one Coupler
              (used for every joint), or a sequence of n - 1 Couplers
              (couplers[k] joins car k and car k + 1; None entries take the
              defaults).
    torque    N m: a number (every wheel), n values (each car, as
              set_car_brake_torque()) or 4 n values (each wheel, numbered
              through the train).
    brake_delay  s: a number d gives car k the delay k d (a propagation
              delay along the train, as vtbrake-run --brake-delay); a
              sequence of n values gives each car its own.
    options   as Integrator.

    Everything is copied, as by Integrator.  A Train of one car is exactly
    an Integrator of that vehicle (same numbers, same summary).  In a train,
    wheels are numbered 0..4n-1 through the train; the scalar quantities
    that name "the car body" (speed, distance, braking_distance, ...) are
    the leading car's, stopped means every car has stopped, and the
    energies are the whole train's.  Per car: car(k, q), cars[k],
    car_state(k); per coupler: coupler(k, q), coupler_values(q).
    """

    def __init__(self, cars, track=None, contact=None, couplers=None, *, torque=None,
                 brake_delay=None, step_callback=None, iteration_callback=None, **options):
        self._init_fields()
        made = []
        try:
            if isinstance(cars, (Vehicle, Coupler, str, bytes)):
                raise TypeError("Train(): cars must be a sequence of Vehicle or a number "
                                "of cars, got %r" % (cars,))
            try:
                n = operator.index(cars)
            except TypeError:
                cars = list(cars)
                n = len(cars)
            else:
                # n default cars; for an n out of range the library refuses n
                # before it reads the (then empty) array.
                cars = [None] * n if 1 <= n <= MAX_CARS else []
            vehicles = [_component(v, Vehicle, made, "Train()") for v in cars]
            track = _component(track, Track, made, "Train()")
            contact = _component(contact, Contact, made, "Train()")
            joints = None
            if couplers is not None and len(vehicles) > 1:
                if isinstance(couplers, Coupler):
                    couplers = [couplers] * (len(vehicles) - 1)
                else:
                    couplers = list(couplers)
                    if len(couplers) != len(vehicles) - 1:
                        raise ValueError("Train(): %d cars need %d couplers, got %d"
                                         % (len(vehicles), len(vehicles) - 1, len(couplers)))
                couplers = [_component(c, Coupler, made, "Train()") for c in couplers]
                joints = (c_void_p * len(couplers))(*[c._h for c in couplers])
            handles = (c_void_p * max(1, len(vehicles)))(*[v._h for v in vehicles])
            out = c_void_p()
            st = L.vtb_integrator_create_train(n, handles,
                                               None if joints is None else joints,
                                               track._h, contact._h, byref(out))
            if st != 0:
                raise make_error(st, "a train has 1..%d cars, got %d" % (MAX_CARS, n)
                                 if st == Status.E_RANGE else "", "vtb_integrator_create_train")
            if not out.value:
                raise make_error(Status.E_NOMEM, "returned no handle",
                                 "vtb_integrator_create_train")
            self._adopt(out.value)
            self._copied(vehicles, track, contact)
        finally:
            for obj in made:
                obj.close()
        self._configure("Train()", options, torque, step_callback, iteration_callback,
                        brake_delay)

    def _repr_extra(self):
        return " cars=%d%s" % (self._n_cars, Integrator._repr_extra(self))
