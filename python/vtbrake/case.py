"""One braking case as vtbrake-run runs it: run_case(**case) -> summary.

A *case* is a set of keywords named like vtbrake-run's long flags, with
``-`` written ``_`` (``--speed-kmh 185`` is ``speed_kmh=185``)::

    import vtbrake
    s = vtbrake.run_case(speed_kmh=185, torque_knm=7, gradient_permille=5,
                         irregularity="german-low", short_wave=True, seed=3)
    s["braking_distance_m"], s["wheels"][0]["max_vertical_force_N"]

run_case() hands the keywords, as vtbrake-run's flags, to the tools' case
library (libvtbcase.so, tools/vtbcase.h): the one flag table, case model,
composition of the handles and run loop of vtbrake-run itself.  Its summary
has the keys and the values of vtbrake-run's JSON at full precision:
formatted with the CLI's printf formats it is the CLI's output line for
line (wall_time_s aside, the wall time of the run itself).  A package
built without the tools raises ImportError.

The keywords and their defaults (those of vtbrake-run) are CASE_DEFAULTS:

=====================  ==========================================================
speed_kmh              initial speed, km/h (185)
torque_knm             brake torque per wheel, kN m (7)
gradient_permille      gradient, per mille, positive downhill (0)
surface                "dry" | "wet" (dry)
contact                "polach" | "rigid" (polach)
decel                  deceleration of the rigid law, m/s^2 (2.55)
track                  "circular" | "long" | "rigid" (circular)
ring_length            ring length, m (120; for a train the shortest ring that
                       holds it, unless given)
track_length           long track length, m (1200)
dt                     time step, s (2e-4)
tmax                   maximum simulated time, s (60)
tolerance              vehicle/track iteration tolerance, N (100)
brake_rise             brake torque rise time, s (0)
monitor                chainage of a rail monitor point, m (None: none)
irregularity           None/"none", "german-low", "german-high", "fra-1".."fra-6"
short_wave             "on"/"off" or a bool (off)
seed                   seed of the random profile, a whole number >= 0 (1)
profile_length         length of line the profile covers, m (3000)
gradient_profile       "x0:i0,x1:i1,..." or [(x0, i0), (x1, i1), ...] (None)
sample_rate            sampling rate of the out histories, Hz (1000)
out                    a directory: run_case writes there what vtbrake-run
                       --out writes (the CSV histories, rail_envelope.csv);
                       None: nothing (not a keyword of setup_case)
cars                   number of cars, 1..64 (1)
car_torques_knm        "T1,T2,..." or a sequence, one a car (None)
coupler_stiffness      N/m (None: the library's default)
coupler_damping        N s/m (None: the library's default)
coupler_slack          m (None: the library's default)
brake_delay            car k brakes k * brake_delay s late (0)
=====================  ==========================================================

vtbrake-run's other case flags are keywords too, with their CLI defaults
(hold_speed_kmh, distance_max, wsp, heat, ambient_c, disc_initial_c,
discs_per_wheel, emissivity, fade_per_k, mode, rail_temperature_change);
on/off flags take a bool.  A keyword given as None takes its default.  Hyphenated spellings of the names (``"speed-kmh"``, as in a shell history)
are accepted too, when passed as ``run_case(**{"speed-kmh": 185})``.

Errors: an unknown keyword is a TypeError naming it; a value vtbrake-run
itself refuses (a surface that is not dry or wet, a seed that is not a
whole number, ...) is a ValueError ``keyword: --flag value: why`` with the
CLI's line; a value the library refuses raises VtbInvalidError (a
ValueError) whose errmsg is vtbrake-run's line (``--dt -1: integrator.dt:
option dt must be ...``); a run that fails (no convergence, a wheel off the
end of a long track) raises the VtbError of that failure.

Case files (docs/cases.md): run_case(case) with a dict in the case-file
format (``vtbrake.load_case(path)``) or a path runs it as ``vtbrake-run
--case`` does; see vtbrake.casefile.
"""

import math
import numbers
import os

__all__ = ["CASE_DEFAULTS", "normalize_case", "setup_case", "run_case"]

#: vtbrake-run's defaults of its documented flags; None = not given.
CASE_DEFAULTS = {
    "speed_kmh": 185.0,
    "torque_knm": 7.0,
    "gradient_permille": 0.0,
    "surface": "dry",
    "contact": "polach",
    "decel": 2.55,
    "track": "circular",
    "ring_length": None,     # 120 m, or the train's ring
    "track_length": 1200.0,
    "dt": 2e-4,
    "tmax": 60.0,
    "tolerance": 100.0,
    "brake_rise": 0.0,
    "monitor": None,
    "irregularity": None,
    "short_wave": False,
    "seed": 1,
    "profile_length": 3000.0,
    "gradient_profile": None,
    "sample_rate": 1000.0,
    "cars": 1,
    "car_torques_knm": None,
    "coupler_stiffness": None,
    "coupler_damping": None,
    "coupler_slack": None,
    "brake_delay": 0.0,
}

_ON_OFF = ("short_wave", "wsp", "heat")
_WORDS = ("surface", "contact", "track", "irregularity", "mode", "out")


def _keywords():
    from ._caselib import flag_names
    return [n.replace("-", "_") for n in flag_names()]


def _flag_value(name, v):
    """A keyword's value as vtbrake-run's command line spells it."""
    if name in _ON_OFF:
        if isinstance(v, bool):
            return "on" if v else "off"
        return v if isinstance(v, str) else repr(v)
    if isinstance(v, bool):
        raise TypeError("%s must be a number, got %r" % (name, v))
    if name in ("gradient_profile", "car_torques_knm", "davis") and not isinstance(v, str):
        try:
            items = list(v)
            if name == "gradient_profile":
                return ",".join("%s:%s" % (_flag_value(name + "[x]", p[0]),
                                           _flag_value(name + "[i]", p[1])) for p in items)
            return ",".join(_flag_value(name + "[k]", t) for t in items)
        except (TypeError, IndexError):
            raise ValueError("%s wants a string or a sequence, got %r" % (name, v)) from None
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        x = float(v)  # as a shell would have it: "-1", not "-1.0"
        if x.is_integer() and abs(x) < 1e15 and (x != 0.0 or math.copysign(1.0, x) > 0):
            return str(int(x))
        return repr(x)
    if isinstance(v, str):
        if name == "irregularity":
            return v.replace("_", "-").lower()
        return v
    if name == "out" and isinstance(v, os.PathLike):
        return os.fspath(v)
    if name in _WORDS:
        raise ValueError("%s must be a string, got %r" % (name, v))
    raise TypeError("%s must be a number, got %r" % (name, v))


def _given(case, caller="run_case"):
    """The keywords given (not None), '-' as '_'; TypeError for unknown ones
    (and for out, but to run_case())."""
    given = {}
    for k, v in case.items():
        given[k.replace("-", "_") if isinstance(k, str) else k] = v
    known = _keywords()
    unknown = [k for k in given if k not in known]
    if unknown:
        raise TypeError("%s() got unexpected keyword argument%s %s; the keywords are "
                        "vtbrake-run's long flags with - as _: %s"
                        % (caller, "s" if len(unknown) > 1 else "",
                           ", ".join(repr(k) for k in unknown), ", ".join(known)))
    if caller == "setup_case" and given.get("out") is not None:
        raise TypeError("setup_case() got the keyword 'out': the Integrator it returns runs "
                        "as its caller runs it (use Integrator.history()); run_case(out=DIR) "
                        "writes vtbrake-run --out's files")
    return {k: v for k, v in given.items() if v is not None}


def _session(case, caller="run_case"):
    """A resolved case-library Session of flag keywords."""
    from ._caselib import Session
    given = _given(case, caller)
    s = Session()
    try:
        flag = None
        try:
            for k, v in given.items():
                flag = k
                s.flag(k.replace("_", "-"), _flag_value(k, v))
            flag = None
            s.resolve()
        except ValueError as e:
            if getattr(e, "errmsg", None) is not None:
                raise
            msg = str(e)
            if msg.startswith("--"):
                flag = msg[2:].split(" ", 1)[0].replace("-", "_")
            raise ValueError("%s: %s" % (flag, msg) if flag else msg) from None
    except BaseException:
        s.close()
        raise
    return s


def normalize_case(**case):
    """The case with every documented keyword present (the defaults filled
    in, as CASE_DEFAULTS) and each value checked by vtbrake-run's flag
    parser (the case library) and converted: numbers as floats (seed and
    cars as int), short_wave as a bool, irregularity as a CLI name or None,
    gradient_profile as a list of (x, permille), car_torques_knm as a list.
    None for any keyword means its default.  TypeError for an unknown
    keyword, ValueError for a value the CLI refuses.  Values only the
    library can judge (a negative dt, ...) pass here and are refused by
    setup_case()."""
    _session(case).close()
    o = dict(CASE_DEFAULTS)
    for k, v in _given(case).items():
        text = _flag_value(k, v)
        if k in _ON_OFF:
            o[k] = text == "on"
        elif k == "irregularity":
            o[k] = None if text == "none" else text
        elif k == "gradient_profile":
            o[k] = [tuple(float(p) for p in seg.split(":")) for seg in text.split(",")]
        elif k == "car_torques_knm":
            o[k] = [float(t) for t in text.split(",")]
        elif k not in CASE_DEFAULTS:  # vtbrake-run's other flags: as given
            o[k] = v
        elif k in ("seed", "cars"):
            o[k] = int(float(text))
        elif k in _WORDS:
            o[k] = text
        else:
            o[k] = float(text)
    return o


def setup_case(**case):
    """The prepared (init() done, not stepped) Integrator -- a Train for
    cars > 1 -- of a case, composed by vtbrake-run's own case library.
    The caller owns it (use it in a ``with`` block) and runs it, e.g.
    ``it.run_until_stop(normalize_case(**case)["tmax"])``; a step callback
    or history() may be added first (they do not change the numbers).
    Keywords and errors as run_case()."""
    from .casefile import is_case_file, setup_case_file
    if is_case_file(case):
        return setup_case_file(case)
    with _session(case, "setup_case") as s:
        return s.build()


def run_case(*case_file, **case):
    """Run one case as vtbrake-run does and return its summary: a dict with
    the keys and values of vtbrake-run's JSON (braking_distance_m, ...,
    wheels, [cars, couplers, car_summary for a train,] energy_residual_rel,
    steps, mean_iterations, wall_time_s).  The keywords are vtbrake-run's
    long flags with - as _ (see CASE_DEFAULTS and the module docstring).

    run_case(case) with one positional argument, a dict in the case-file
    format (docs/cases.md; vtbrake.load_case()) or the path of a case file,
    runs that case as ``vtbrake-run --case`` does (vtbrake.casefile),
    the track-bridge keys of libvtbrake 1.3 included: its summary then has
    vtbrake-run's "rail" object, and a case without a vehicle (``cars:
    []``) the track alone's keys (docs/cases.md).

    The keywords may also be a case-file dict's keys (``run_case(**case)``
    with ``case = vtbrake.load_case(path)``): it runs as run_case(case).

    ``out=DIR`` (with keywords, or beside a case: ``run_case(case,
    out=DIR)``, as --out over run.out) writes into DIR what ``vtbrake-run
    --out DIR`` writes, the same files byte for byte: run.csv, wheels.csv,
    rail.csv with a monitor, couplers.csv for a train, brakes.csv with the
    brake system on, rail_envelope.csv with the "rail" object (and, for a
    case with bridge decks, vtbrake-run's own files).  A directory that
    cannot be written raises OSError.

    The case model, the composition and the run loop are vtbrake-run's
    (libvtbcase.so); ImportError when the package was built without it."""
    from .casefile import is_case_file, load_case, run_case_file, run_session
    if case_file:
        out = case.get("out")
        if len(case_file) > 1 or set(case) - {"out"}:
            raise TypeError("run_case() takes either one case (a case-file dict or a path) and "
                            "out=, or keyword arguments")
        from . import structures
        c = case_file[0]
        if isinstance(c, (str, os.PathLike)):
            c = load_case(c)
        if structures.uses_structures(c):  # bridge decks (issue 25): vtbrake-run runs them
            return structures.run(c, out=out)
        if not isinstance(c, dict):
            raise TypeError("run_case(): a case is a dict in the case-file format or a path, "
                            "got %r" % (type(c).__name__,))
        return run_case_file(c, out=out)
    if is_case_file(case):  # run_case(**load_case(path)): the case file's keys
        case = dict(case)
        return run_case_file(case, out=case.pop("out", None))
    with _session(case) as s:
        return run_session(s)
