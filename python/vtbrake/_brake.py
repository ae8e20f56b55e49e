"""The brake system of an integrator: speed holding, wheel slide protection
and brake heat (libvtbrake 1.1), as a part of Integrator (private module;
the methods are Integrator's)."""

from ctypes import c_double

from ._calls import Call, Reader, install
from ._keys import NUM_WHEELS, BrakeKey, CarBrakeQuantity, WheelBrakeQuantity, resolve
from ._lib import L
from . import _arrays


def _brake_key(key):
    return resolve(BrakeKey, key, "brake key")


class _BrakeSystem:
    """Integrator's brake-system methods (mixed into Integrator)."""

    __slots__ = ()

    def set_brake(self, key, value):
        """Set a brake-system parameter by name ("hold_speed", "wsp",
        "heat_ambient", ...: the lower-case BrakeKey names), BrakeKey or int
        key.  SI units, temperatures in kelvin (vtbrake.h lists defaults and
        sources).  The hold_ and wsp_ keys can change at any time, also from
        the step callback; the heat_ keys only before the run is prepared
        (VtbStateError afterwards)."""
        key = _brake_key(key)
        self._set_brake(key, _arrays.real(value, "brake key %s"
                                          % getattr(key, "name", str(key)).lower()))

    def update_brake(self, **params):
        """set_brake() for each keyword, in order: it.update_brake(hold_speed=55.6,
        wsp=1, heat=1)."""
        for name, value in params.items():
            self.set_brake(name, value)

    def get_brake(self, key):
        """A brake-system parameter (name, BrakeKey or int key)."""
        return self._get_brake(_brake_key(key))

    def brake_bounds(self, key):
        """(min, max): the values set_brake accepts for a key, both ends
        included; whole numbers only for the on/off keys and heat_discs."""
        return self._brake_bounds(_brake_key(key))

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
        return self._wheel_brake(self._index(k, NUM_WHEELS * self._n_cars, "wheel"), key)

    def wheel_brake_values(self, quantity):
        """A per-wheel brake quantity of every wheel, as a numpy array."""
        key = resolve(WheelBrakeQuantity, quantity, "wheel brake quantity")
        return _arrays.collect(self._wheel_brake, key, NUM_WHEELS * self._n_cars)

    def car_brake(self, k, quantity):
        """A quantity of car k's speed-holding controller (name,
        CarBrakeQuantity or int key): hold_active, hold_error (m/s),
        hold_settled, hold_settle_time (s, -1 if not), hold_error_max (m/s,
        since settling), hold_torque, hold_feedforward, hold_integral (N m
        per wheel), grade_force (N)."""
        key = resolve(CarBrakeQuantity, quantity, "car brake quantity")
        return self._car_brake(self._index(k, self._n_cars, "car"), key)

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


install(_BrakeSystem, {
    "_set_brake": Call("vtb_integrator_set_brake"),
    "_get_brake": Reader("vtb_integrator_get_brake"),
    "_brake_bounds": Reader("vtb_integrator_brake_bounds", c_double, outs=2),
    "_wheel_brake": Reader("vtb_integrator_get_wheel_brake"),
    "_car_brake": Reader("vtb_integrator_get_car_brake"),
})
