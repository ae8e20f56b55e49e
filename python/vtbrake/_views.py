"""Wheel and Car: views of one wheel or one car of an Integrator (private
module; re-exported by :mod:`vtbrake`).  Their attributes are the rows of
_quantities.WHEEL_QUANTITIES and CAR_QUANTITIES."""

from ._calls import keyed_properties
from ._keys import NUM_WHEELS
from ._quantities import CAR_QUANTITIES, WHEEL_QUANTITIES


class _View:
    """One numbered part (wheel or car) of an integrator."""

    __slots__ = ("integrator", "index")

    def __init__(self, integrator, index):
        self.integrator = integrator
        self.index = index

    def __repr__(self):
        return "<vtbrake.%s %d of %r>" % (type(self).__name__, self.index, self.integrator)


class Wheel(_View):
    """A view of one wheel (0..3, front to rear; in a Train 0..4n-1,
    numbered through the train) of an Integrator: one attribute per wheel
    quantity.  The view keeps its integrator alive;
    once the integrator is closed, reading raises VtbClosedError."""

    __slots__ = ()


class Car(_View):
    """A view of one car (0..n-1, front to rear) of a Train (or the one car
    of an Integrator): one attribute per car quantity (chainage, speed,
    deceleration, pitch, bounce, distance, brake_delay, first_wheel,
    max_deceleration, offset), its four wheels and its state.  The view
    keeps its integrator alive; once that is closed, reading raises
    VtbClosedError."""

    __slots__ = ()

    @property
    def wheels(self):
        """The car's four Wheel views (train-wide indices 4k .. 4k+3)."""
        first = NUM_WHEELS * self.index
        return tuple(Wheel(self.integrator, first + j) for j in range(NUM_WHEELS))

    def state(self):
        """(q, qd, qdd) of this car, as Integrator.car_state()."""
        return self.integrator.car_state(self.index)


def _view(cls, rows, what, enum_name, read, writers=None):
    """Complete a view class: get(quantity) and values() through the
    integrator's keyed getter ``what`` (wheel() or car()), one property
    per row of the table, and QUANTITIES."""
    def get(self, quantity):
        return getattr(self.integrator, what)(self.index, quantity)

    def values(self):
        it_get = getattr(self.integrator, what)
        return {name: it_get(self.index, key) for name, key, _, _ in rows}

    get.__doc__ = "A %s quantity by name, %s or int key." % (what, enum_name)
    values.__doc__ = "All %s quantities as a dict." % what
    for name, fn in (("get", get), ("values", values)):
        fn.__qualname__ = "%s.%s" % (cls.__name__, name)
        setattr(cls, name, fn)
    cls.QUANTITIES = tuple(keyed_properties(cls, rows, read, writers=writers))


def _read_wheel(view, key):
    return view.integrator._wheel(view.index, key)


def _write_target(view, key, value):
    view.integrator.set_brake_torque(value, wheel=view.index)


def _read_car(view, key):
    return view.integrator._car(view.index, key)


_view(Wheel, WHEEL_QUANTITIES, "wheel", "WheelQuantity", _read_wheel,
      {"target_torque": _write_target})
_view(Car, CAR_QUANTITIES, "car", "CarQuantity", _read_car)
