"""What every handle class shares (private module): _Handle owns one C
handle and turns failed calls into VtbErrors; _Parametrised adds the keyed
parameters of the four components (Vehicle, Track, Contact, Coupler)."""

import weakref
from ctypes import byref, c_void_p

from ._arrays import is_number
from ._calls import Call, Reader, install, keyed_properties
from ._errors import VtbClosedError, make_error
from ._keys import KeyFlag, Option, Quantity, Status, TrackKey, VehicleKey, key_info, resolve
from ._lib import L, errmsg

#: The library version (vtb_version_number) that introduced a key; keys not
#: listed are 1.0's.  parameters() and energy() leave out what an older
#: 1.x library does not know.
_SINCE = {VehicleKey.LENGTH: 10100, Quantity.ENERGY_COUPLER_DAMPING: 10100,
          Option.STAND_TIME: 10200, TrackKey.ALPHA: 10300,
          TrackKey.RAIL_TEMPERATURE_CHANGE: 10300, TrackKey.FREE_ENDS: 10300,
          Quantity.ENERGY_PLASTIC_WORK: 10300, Quantity.ENERGY_RAIL_LOAD_WORK: 10300,
          Quantity.ENERGY_INTERFACE_WORK: 10300, Quantity.ENERGY_RESISTANCE_WORK: 10300,
          VehicleKey.DAVIS_A: 10300, VehicleKey.DAVIS_B: 10300, VehicleKey.DAVIS_C: 10300,
          Option.DAVIS_LEAD_C: 10300, Option.STAND_HOLD_AT_REST: 10300}


def known(key):
    """True if the loaded library knows key (see _SINCE)."""
    return L.version_number >= _SINCE.get(key, 0)


class _Handle:
    """Owns one C handle: frees it exactly once (close(), ``with``, garbage
    collection or interpreter exit, whichever comes first).

    The handle classes have ``__slots__``: assigning an attribute they do
    not have (a typo such as ``it.stop_sped = 0.5``) raises AttributeError
    instead of creating it.  A subclass of your own without ``__slots__``
    gets a ``__dict__`` again and may carry attributes of its own."""

    __slots__ = ("_h", "_finalizer", "__weakref__")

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


def component(obj, cls, made, who):
    """obj, or a new cls() (appended to made) for None; checked open."""
    if obj is None:
        obj = cls()
        made.append(obj)
    if not isinstance(obj, cls):
        raise TypeError("%s: expected a %s, got %r" % (who, cls.__name__, obj))
    if obj.closed:
        raise VtbClosedError(Status.E_NULL, "the %s is closed" % cls.__name__, who)
    return obj


def new_handle(create, function, *args):
    """The handle create(*args, &out) makes; its VtbError if it fails."""
    out = c_void_p()
    s = create(*args, byref(out))
    if s != 0:
        raise make_error(s, "", function)
    if not out.value:
        raise make_error(Status.E_NOMEM, "returned no handle", function)
    return out.value


class _Parametrised(_Handle):
    """Shared machinery of the four components: keyed get/set, keyword
    arguments, parameters().  A subclass is made by :func:`parametrised`."""

    __slots__ = ()
    _key_enum = None
    _what = "parameter"
    #: Python attribute name -> key, filled in by parametrised()
    _names = {}

    def _key(self, key):
        if isinstance(key, str) and key in self._names:
            return self._names[key]
        return resolve(self._key_enum, key, "%s %s" % (type(self).__name__.lower(), self._what))

    def _set(self, key, value):
        if not is_number(value):
            raise TypeError("%s.%s must be a real number, got %r"
                            % (type(self).__name__, self._attr_of(key), value))
        self._set_c(key, float(value))

    def _attr_of(self, key):
        for name, k in self._names.items():
            if k == key:
                return name
        return str(key)

    def _init_params(self, params):
        """update(**params) of a new object; closes it if that fails."""
        try:
            self.update(**params)
        except BaseException:
            self.close()
            raise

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
        return {name: self._get(key) for name, key in self._names.items() if known(key)}


def parametrised(cls, prefix, docs, names=None):
    """Complete a component class: its C handle functions vtb_<prefix>_*
    (free, errmsg, get -> _get, set -> _set_c) and one read/write property
    per key of the library's set (cls._key_enum, in key order): named as
    the library names it, or names[key] where the Python name differs
    (Track.E), documented by docs[key] (else by the library's unit), a
    bool for a switch (VTB_KEY_SWITCH), a float otherwise.  A key the
    library adds gets its property without a change here."""
    cls._free_name = "vtb_%s_free" % prefix
    cls._errmsg_name = "vtb_%s_errmsg" % prefix
    install(cls, {
        "_get": Reader("vtb_%s_get" % prefix, message="unknown %s key %%d" % prefix),
        "_set_c": Call("vtb_%s_set" % prefix),
    })
    names = names or {}
    rows = []
    for key in cls._key_enum:
        info = key_info(key)
        doc = docs.get(key) or "%s, %s (%g)." % (info.name, info.unit or "0 or 1", info.default)
        rows.append((names.get(key, info.name), key, doc,
                     bool if KeyFlag.SWITCH in info.flags else float))
    cls._names = keyed_properties(cls, rows, cls._get, cls._set)
    cls.PARAMETERS = tuple(cls._names)
    return cls
