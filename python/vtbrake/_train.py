"""Train: the integrator of n cars joined by couplers (private module;
re-exported by :mod:`vtbrake`)."""

import operator
from ctypes import byref, c_void_p

from ._contact import Contact
from ._coupler import Coupler
from ._errors import make_error
from ._handle import component
from ._integrator import Integrator
from ._keys import MAX_CARS, Status, TrackKey, TrackKind
from ._lib import L
from ._track import Track
from ._vehicle import Vehicle


def _case_layout(vehicles, track, options):
    """(ring length or None, start chainage or None) that the case model
    (tools/case.c's vtbc_train_layout(), as vtbrake-run --cars N resolves
    it) gives a train of these cars on this track, where neither is given:
    None where it is given or the case model leaves the library's default
    (one car; the ring of a track whose length was given or that is not
    circular).  Asked of the case library (libvtbcase.so), so that the rule
    exists once; a package without the tools raises ImportError when a
    train needs it."""
    if len(vehicles) < 2:
        return None, None
    need_ring = track.kind == TrackKind.CIRCULAR and not track.length_given
    need_start = "start_chainage" not in options
    if not (need_ring or need_start):
        return None, None
    try:
        from ._caselib import train_layout
        start, ring = train_layout([v.length for v in vehicles], [v.lc for v in vehicles],
                                   [v.lt for v in vehicles], track.spacing)
    except ImportError as e:
        raise ImportError("Train(): a train's default layout (its start chainage, the ring's "
                          "length) is the case model's, in the case library, which this "
                          "package lacks: give start_chainage= and a Track with its length, "
                          "or build with the tools (%s)" % (e,)) from None
    return (ring if need_ring else None), (start if need_start else None)


class Train(Integrator):
    """The integrator of a train (libvtbrake 1.1): n cars, front to rear,
    joined by n - 1 couplers, all on one track with one contact law.

    ``Train(cars, track=None, contact=None, couplers=None, *, torque=None,
    brake_delay=None, step_callback=None, iteration_callback=None,
    **options)``

    cars      a sequence of Vehicle (cars[0] leading; cars may differ), or an
              int n for n default Vehicles.  1..MAX_CARS (64), or 0 (an
              empty sequence) for the track alone, without a vehicle (since
              1.3): the codes' load-model analyses with rail loads
              (add_rail_load), temperatures and the static solve; its
              summary() has no vehicle field.  Car k + 1's
              body centre starts (L_k + L_(k+1)) / 2 behind car k's, L the
              cars' Vehicle.length; start_chainage places the leading car.
              Defaults as the case model's (vtbrake-run, case files): the
              leading car at 50 m + the train's length, i.e. the last car's
              body centre at 50 m, and on a circular track whose length was
              not given (Track.length_given) the shortest ring of whole
              support spacings that holds the wheels with 20 m to spare
              each side (110.4 m for 3 default cars); one car: 120 m and
              50 m, the library's defaults.  So Train(3) gives
              vtbrake-run --cars 3's numbers.  The rule is the case
              library's (libvtbcase.so): a package built without the
              tools needs start_chainage and a track length for a train.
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

    __slots__ = ()

    def __init__(self, cars, track=None, contact=None, couplers=None, *, torque=None,
                 brake_delay=None, step_callback=None, iteration_callback=None, **options):
        self._init_fields()
        made = []
        restore = None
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
                cars = [None] * n if 0 <= n <= MAX_CARS else []
            vehicles = [component(v, Vehicle, made, "Train()") for v in cars]
            track = component(track, Track, made, "Train()")
            contact = component(contact, Contact, made, "Train()")
            joints = None
            if couplers is not None and len(vehicles) > 1:
                if isinstance(couplers, Coupler):
                    couplers = [couplers] * (len(vehicles) - 1)
                else:
                    couplers = list(couplers)
                    if len(couplers) != len(vehicles) - 1:
                        raise ValueError("Train(): %d cars need %d couplers, got %d"
                                         % (len(vehicles), len(vehicles) - 1, len(couplers)))
                couplers = [component(c, Coupler, made, "Train()") for c in couplers]
                joints = (c_void_p * len(couplers))(*[c._h for c in couplers])
            handles = (c_void_p * max(1, len(vehicles)))(*[v._h for v in vehicles])
            out = c_void_p()
            ring, start = _case_layout(vehicles, track, options)
            if start is not None:
                options = dict(options, start_chainage=start)
            if ring is not None:  # the integrator copies the track: set, create, restore
                restore = (track, track.length)
                track._set_c(TrackKey.LENGTH, ring)
            st = L.vtb_integrator_create_train(n, handles,
                                               None if joints is None else joints,
                                               track._h, contact._h, byref(out))
            if st != 0:
                raise make_error(st, "a train has 0..%d cars, got %d" % (MAX_CARS, n)
                                 if st == Status.E_RANGE else "", "vtb_integrator_create_train")
            if not out.value:
                raise make_error(Status.E_NOMEM, "returned no handle",
                                 "vtb_integrator_create_train")
            self._adopt(out.value)
            self._copied(vehicles, track, contact)
        finally:
            if restore is not None:
                restore[0]._set_c(TrackKey.LENGTH, restore[1])
            for obj in made:
                obj.close()
        self._configure("Train()", options, torque, step_callback, iteration_callback,
                        brake_delay)

    def _repr_extra(self):
        return " cars=%d%s" % (self._n_cars, Integrator._repr_extra(self))
