"""An integrator's results: summary() as vtbrake-run prints it, and
history(), the recording of quantities along a run (private module; the
methods are Integrator's)."""

import re

from . import _arrays
from ._keys import NUM_DOF, NUM_WHEELS, CarQuantity, CouplerQuantity, Quantity, WheelQuantity
from ._quantities import CAR_KEYS, COUPLER_KEYS, MONITOR_KEYS, QUANTITY_KEYS, WHEEL_KEYS

_RECORD_RE = re.compile(r"^(wheel|monitor|car|coupler)(?:\[(\d+)\]|(\d+))?\.(\w+)$")


class _Results:
    """Integrator's summary() and history() (mixed into Integrator)."""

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
        gives exactly the single car's summary.

        Without a vehicle (a Train of 0 cars, libvtbrake 1.3) the vehicle's
        keys are left out, as vtbrake-run does for ``cars: []``: time_s,
        cars (0), rail (rail_summary(), the envelope), energy_residual_J,
        steps, mean_iterations, wall_time_s."""
        g = self._get
        if self._n_cars == 0:  # the track alone (a Train of 0 cars, since 1.3)
            return {
                "time_s": g(Quantity.TIME),
                "cars": 0,
                "rail": self.rail_summary(),
                "energy_residual_J": g(Quantity.ENERGY_RESIDUAL),
                "steps": int(g(Quantity.STEPS)),
                "mean_iterations": g(Quantity.MEAN_ITERATIONS),
                "wall_time_s": self._wall,
            }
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
            return spec, (lambda: self.state()[i]), NUM_DOF
        m = _RECORD_RE.match(spec)
        if m is None:
            key = QUANTITY_KEYS(spec)
            return spec, (lambda: self._get(key)), None
        group, i1, i2, name = m.groups()
        index = i1 if i1 is not None else i2
        get, keys, count = {
            "wheel": (self._wheel, WHEEL_KEYS, NUM_WHEELS * self._n_cars),
            "car": (self._car, CAR_KEYS, self._n_cars),
            "coupler": (self._coupler, COUPLER_KEYS, self._n_cars - 1),
            "monitor": (self._monitor, MONITOR_KEYS, self._n_monitor),
        }[group]
        key = keys(name)
        if index is None:
            return spec, (lambda: _arrays.collect(get, key, count)), count
        k = int(index)
        return spec, (lambda: get(k, key)), None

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
        ones), always including "time", and for a train of n > 1 cars
        "coupler_force" and "coupler_elongation" (N and m, positive in
        tension; shape (samples, n - 1)).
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
