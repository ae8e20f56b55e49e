"""Case files (docs/cases.md): the JSON format of ``vtbrake-run --case`` and
``--print-case``, in Python.

    import vtbrake
    case = vtbrake.load_case("examples/cases/wet-rail.json")
    case["contact"]["mu0"], case["cars"][0]["torque"]
    s = vtbrake.run_case(case)          # the CLI's JSON, as a dict

The case model is the tools' own: this module hands the JSON to
libvtbcase.so (tools/vtbcase.h, the case library vtbrake-run and
vtbrake-sweep are made of) and reads back what it prints, so that
parsing, validation, resolution, the composed handles and the run loop
exist once, in C.

load_case(path) gives the *effective* case: a dict in the file format with
every key present -- the dict ``vtbrake-run --case path
--print-case=resolved`` prints.  run_case(case) runs it through the same
library, so it gives the CLI's numbers bit for bit.

Errors: a bad file (not JSON, an unknown key named with its key path such
as ``track.kzz``, a wrong type, a duplicate key, a value the library
refuses) is a ValueError whose text is vtbrake-run's line without its
``vtbrake-run: ``.  A package built without the tools raises ImportError.
"""

import json
import os

from ._caselib import Session

__all__ = ["load_case", "check_case", "is_case_file", "setup_case_file", "run_case_file",
           "print_case"]

FORMAT = "vtbrake-case 1"
#: the top-level keys of a case file
TOP_KEYS = ("vehicle", "cars", "couplers", "track", "contact", "integrator", "brake", "run",
            "loads", "format")
# what a resolved case (--print-case=resolved, load_case()) says it is
FORMAT_RESOLVED = "vtbrake-case 1, resolved: every value pinned, not for editing"


def is_case_file(case):
    """Whether a dict is a case in the case-file format (a load_case()
    result, or any part of the format) rather than run_case()'s flag
    keywords: it has a key only a case file has, or ``cars``, ``track``
    or ``contact`` (both a flag and a block) as an array or an object."""
    if not isinstance(case, dict):
        return False
    both = ("cars", "track", "contact")
    return (any(k in case for k in TOP_KEYS if k not in both) or
            isinstance(case.get("cars"), list) or isinstance(case.get("track"), dict) or
            isinstance(case.get("contact"), dict))


def _plain(e):
    """A ValueError with vtbrake-run's line (a library refusal's too)."""
    return ValueError(getattr(e, "errmsg", None) or str(e))


def load_case(path):
    """The effective case of a case file: a dict in the file format with
    every key (what ``vtbrake-run --case path --print-case=resolved``
    prints).  ValueError with vtbrake-run's line (without "vtbrake-run: ")
    for a bad file, a value the library refuses included.  A case with
    bridge decks (issue 25) is vtbrake-run's (vtbrake.structures)."""
    from . import structures
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, ValueError):
        data = None  # the case library below says what is wrong, as the CLI
    if isinstance(data, dict) and structures.uses_structures(data):
        return structures.load(path)
    with Session() as s:
        s.load_file(os.fspath(path))
        s.resolve()
        text = s.print(True)
        try:
            s.build().close()
        except ValueError as e:
            raise _plain(e) from None
    return json.loads(text)


def print_case(case, resolved=False):
    """A case dict as ``vtbrake-run --print-case`` prints it (the JSON text
    to edit), or ``--print-case=resolved`` (every value pinned)."""
    with _session(case) as s:
        return s.print(resolved)


def _session(case, name=None, out=None):
    """A resolved Session of a case dict (any part of the format); out: a
    directory, as --out over the file."""
    if not isinstance(case, dict):
        raise TypeError("a case is a dict in the case-file format, got %r"
                        % (type(case).__name__,))
    s = Session()
    try:
        s.load_json(json.dumps(case), name)
        if out is not None:
            s.flag("out", os.fspath(out))
        s.resolve()
    except BaseException:
        s.close()
        raise
    return s


def check_case(case, name=None):
    """Compose the handles of a case dict as vtbrake-run does and free them:
    a bad value is a ValueError with the CLI's one line, ``[name: ]key.path:
    message``."""
    with _session(case, name) as s:
        try:
            s.build().close()
        except ValueError as e:
            raise _plain(e) from None


def setup_case_file(case):
    """The prepared Integrator (a Train for more than one car) of a case
    dict (a load_case() result, or any part of the format over the
    defaults), composed as vtbrake-run composes it.  The caller owns it."""
    with _session(case) as s:
        return s.build()


def _resistance_summary(s, on):
    """The summary with the running resistance's keys as vtbrake-run prints
    them: only with a resistance on (tools/caserun.c's
    vtbc_uses_resistance())."""
    if not on:
        s.pop("resistance_energy_J", None)
        for car in s.get("car_summary", []):
            car.pop("resistance_energy_J", None)
    return s


def run_case_file(case, out=None):
    """Run a case dict as vtbrake-run runs it (the same run loop: static
    solve, or steps to the stop, run.t_max or run.distance_max) and return
    the summary with the keys and values of its JSON, at full precision:
    with the track-bridge keys in use its "rail" object, a case without a
    vehicle the track alone's keys.  With run.out, or ``out`` (a directory,
    as vtbrake-run --out over the file), the files vtbrake-run writes there:
    the CSV histories and, with the "rail" object, rail_envelope.csv."""
    with _session(case, out=out) as s:
        return run_session(s)


def run_session(s):
    """Build, run and summarise a resolved case-library Session (with
    run.out, writing there what vtbrake-run writes)."""
    with s.build() as it:
        wall = s.run(it)
        if s.info(4):  # the files of the CLI's summary (rail_envelope.csv)
            s.summary_json(it, wall)
        out = _resistance_summary(it.summary(resistance=True), s.info(3))
        if s.info(0):
            rail = it.rail_summary(bool(s.info(1)))
            if "rail" in out:  # the track alone's summary has it (the envelope)
                out["rail"] = rail
            else:  # the CLI's place: before energy_residual_rel
                keys = list(out)
                at = keys.index("energy_residual_rel")
                out = dict([(k, out[k]) for k in keys[:at]] + [("rail", rail)] +
                           [(k, out[k]) for k in keys[at:]])
    out["wall_time_s"] = wall
    return out
