"""The tables of what an integrator is set with and reports (private
module): one row (name, key, doc[, type]) per option, quantity, wheel, car
and coupler quantity, and the KeyTable that finds a key by name.  The
names are the attributes of Integrator, Wheel and Car, and the names that
get(), wheel(), car(), coupler(), monitor() and history() accept."""

from ._keys import (CarQuantity, CouplerQuantity, KeyTable, document, MonitorQuantity, Option, Quantity,
                    WheelQuantity)

OPTIONS = [
    ("dt", Option.DT, "Time step, s (2e-4).  Only before the run is prepared."),
    ("beta", Option.BETA, "Newmark beta (0.25).  Only before the run is prepared."),
    ("gamma", Option.GAMMA, "Newmark gamma (0.5).  Only before the run is prepared."),
    ("tolerance", Option.TOLERANCE,
     "Vehicle/track iteration tolerance on every vertical contact force change, N (100)."),
    ("max_iterations", Option.MAX_ITERATIONS, "Vehicle/track iterations allowed a step (50).",
     int),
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
    ("davis_lead_c", Option.DAVIS_LEAD_C,
     "The leading car's extra aerodynamic term (the train's nose and tail), "
     "N s^2/m^2 per whole car (0), added to its davis_c; the half vehicle takes half.  "
     "Can change during a run; since 1.3."),
    ("stand_hold_at_rest", Option.STAND_HOLD_AT_REST,
     "How the wheels pass to held when the train starts to stand, a switch (0): "
     "0, every wheel is held at once; 1, each wheel stays on the Polach law until its "
     "rim and longitudinal speed have come to rest (at most 1e-4 m/s, or a change of "
     "sign), then is held: no spike in the contact and support forces at the stop "
     "(docs/bridge.md section 10).  Only before the run is prepared; since 1.3."),
]
OPTION_KEYS = KeyTable(Option, "option", OPTIONS, extra={"speed": Option.SPEED})

QUANTITIES = [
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
QUANTITY_KEYS = KeyTable(Quantity, "quantity", QUANTITIES,
                         extra={m.name.lower(): m for m in Quantity})

ENERGY = [(m.name[len("ENERGY_"):].lower(), m) for m in Quantity
           if m.name.startswith("ENERGY_")]

COUPLER_QUANTITIES = [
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
COUPLER_KEYS = KeyTable(CouplerQuantity, "coupler quantity", COUPLER_QUANTITIES)
MONITOR_KEYS = KeyTable(MonitorQuantity, "monitor quantity", [],
                        extra={m.name.lower(): m for m in MonitorQuantity})

WHEEL_QUANTITIES = [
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
    ("locked_time", WheelQuantity.LOCKED_TIME,
     "Total time locked while the car body moved faster than 5 km/h, s (since 1.3: a "
     "wheel held as the car comes to rest is not locked).", float),
    ("lock_events", WheelQuantity.LOCK_EVENTS,
     "Number of times the wheel locked with the car body faster than 5 km/h.", int),
    ("release_events", WheelQuantity.RELEASE_EVENTS,
     "Number of times a counted lock was released.", int),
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
     "Time of the first counted lock, s; -1 if none.", float),
]
WHEEL_KEYS = KeyTable(WheelQuantity, "wheel quantity", WHEEL_QUANTITIES)

CAR_QUANTITIES = [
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
    ("resistance_force", CarQuantity.RESISTANCE_FORCE,
     "Running resistance on the car body as the last step used it (the half vehicle's "
     "half of the Davis law), N, positive against forward motion; since 1.3.", float),
    ("resistance_energy", CarQuantity.RESISTANCE_ENERGY,
     "Work done against the car's running resistance since the start, J; since 1.3.",
     float),
]
CAR_KEYS = KeyTable(CarQuantity, "car quantity", CAR_QUANTITIES)

#: The unit of every quantity, by table and lower-case key name ("" for a
#: count, a flag or a ratio); the energies (Quantity.ENERGY_*) are J.
_UNITS = {
    "quantity": {
        "time": "s", "steps": "", "iterations": "", "chainage": "m", "speed": "m/s",
        "deceleration": "m/s^2", "distance": "m", "stopped": "", "braking_distance": "m",
        "braking_time": "s", "mean_deceleration": "m/s^2", "mean_iterations": "",
        "gradient": "permille", "speed_at_brake": "m/s", "cars": "",
    },
    "wheel": {
        "vertical_force": "N", "creep_force": "N", "creepage": "", "slip_velocity": "m/s",
        "spin_rate": "rad/s", "locked": "", "torque": "N m", "chainage": "m", "speed": "m/s",
        "friction": "", "locked_time": "s", "lock_events": "", "release_events": "",
        "max_creepage": "", "max_vertical_force": "N", "max_creep_force": "N",
        "frictional_work": "J", "target_torque": "N m", "rail_vertical": "m",
        "rail_longitudinal": "m", "irregularity": "m", "first_lock_time": "s",
    },
    "car": {
        "chainage": "m", "speed": "m/s", "deceleration": "m/s^2", "pitch": "rad", "bounce": "m",
        "distance": "m", "brake_delay": "s", "first_wheel": "", "max_deceleration": "m/s^2",
        "offset": "m", "resistance_force": "N", "resistance_energy": "J",
    },
    "coupler": {
        "force": "N", "elongation": "m", "elongation_rate": "m/s", "spring_force": "N",
        "damper_force": "N", "max_tension": "N", "max_compression": "N",
        "max_elongation": "m", "min_elongation": "m", "elastic_energy": "J",
        "dissipated_energy": "J",
    },
    "monitor": {
        "vertical_displacement": "m", "longitudinal_displacement": "m",
        "vertical_velocity": "m/s", "longitudinal_velocity": "m/s",
        "vertical_acceleration": "m/s^2", "longitudinal_acceleration": "m/s^2",
        "chainage": "m",
    },
}

#: Units of the records that are not keyed quantities.
UNITS = {"q": "m | rad (by DOF: th_c, th_t, phi_k in rad)", "qd": "m/s | rad/s (by DOF)",
         "qdd": "m/s^2 | rad/s^2 (by DOF)", "coupler_force": "N", "coupler_elongation": "m"}


def unit(group, key):
    """The unit of quantity key (an enum member or int) of a table:
    "quantity", "wheel", "car", "coupler" or "monitor"; "" if unknown."""
    name = getattr(key, "name", "").lower()
    if group == "quantity" and name.startswith("energy_"):
        return "J"
    return _UNITS[group].get(name, "")


def _with_unit(group, rows):
    return {row[1]: "%s [%s]" % (row[2], unit(group, row[1]) or "-") for row in rows}


document(Option, {row[1]: row[2] for row in OPTIONS})
_QUANTITY_DOCS = {m: "energy account, J (vtbrake.h)" for _, m in ENERGY}
_QUANTITY_DOCS.update(_with_unit("quantity", QUANTITIES))
document(Quantity, _QUANTITY_DOCS)
document(WheelQuantity, _with_unit("wheel", WHEEL_QUANTITIES))
document(CarQuantity, _with_unit("car", CAR_QUANTITIES))
document(CouplerQuantity, _with_unit("coupler", COUPLER_QUANTITIES))
document(MonitorQuantity, {m: "rail response at the point [%s]" % unit("monitor", m)
                           for m in MonitorQuantity})
