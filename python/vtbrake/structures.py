"""Bridge decks from Python (issue 25 item 5): a case with the keys
``structures`` and ``staged`` (docs/cases.md, "Bridge decks") is loaded and
run by the tools' own case model, ``vtbrake-run`` (tools/case_structures.c,
on libvtbstruct), so that Python gives the CLI's numbers, messages and key
paths without a second copy of the parser, the staged analysis or the code
check.  ``vtbrake.load_case`` and ``vtbrake.run_case`` call this for such a
case; it can be used directly too::

    s = vtbrake.structures.run("examples/cases/uic-774-3/e1-3.json", out="e13")
    s["structures"][0]["bearings"][0]["force_max_kN"]      # docs/cases.md, "Output"
    env = vtbrake.structures.read_envelope("e13")         # the rail's stress along x

The program: ``$VTBRAKE_RUN`` if set, else the ``vtbrake-run`` beside this
package's library (the build tree's ``tools/``, an installation's ``bin/``),
else the one on ``PATH``; RuntimeError if none is found (a build with
``-Dtools=false`` has none).
"""
import csv
import json
import os
import shutil
import subprocess
import tempfile

from ._errors import VtbError

__all__ = ["uses_structures", "program", "load", "run", "read_envelope", "read_bearings"]

KEYS = ("structures", "staged")


def uses_structures(data):
    """Whether a case dict (a file's content) uses the bridge-deck keys."""
    return isinstance(data, dict) and any(k in data for k in KEYS)


def program():
    """The path of the vtbrake-run program this package runs decks with."""
    env = os.environ.get("VTBRAKE_RUN")
    if env:
        return env
    candidates = []
    try:
        from . import _buildinfo as bi
        if bi.BUILD_TREE and bi.LIBRARY:  # <build>/lib/libvtbrake.so -> <build>/tools
            build = os.path.dirname(os.path.dirname(bi.LIBRARY))
            candidates.append(os.path.join(build, "tools", "vtbrake-run"))
        else:
            candidates.append(os.path.join(bi.PREFIX, "bin", "vtbrake-run"))
    except ImportError:
        pass
    for p in candidates:
        if os.access(p, os.X_OK):
            return p
    p = shutil.which("vtbrake-run")
    if p:
        return p
    raise RuntimeError("a case with bridge decks (structures, staged) runs with the tools' "
                       "vtbrake-run, which was not found: build the tools (-Dtools=true) or "
                       "set VTBRAKE_RUN to its path")


def _call(args, what, temporary=None):
    p = subprocess.run([program()] + list(args), capture_output=True, text=True)
    msg = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else ""
    if msg.startswith("vtbrake-run: "):
        msg = msg[len("vtbrake-run: "):]
    if temporary and msg.startswith(temporary + ": "):  # a dict's case: no file to name
        msg = msg[len(temporary) + 2:]
    if p.returncode == 2:
        raise ValueError(msg)
    if p.returncode != 0:
        # the run failed (exit 1: the coupled solve did not converge, a
        # library call failed): the CLI's message
        raise VtbError(-6, msg, "vtbrake-run (%s)" % what, strerror="the run failed")
    return json.loads(p.stdout)


def _case_file(case, tmp):
    if isinstance(case, (str, os.PathLike)):
        return os.fspath(case)
    path = os.path.join(tmp, "case.json")
    with open(path, "w") as f:
        json.dump(case, f)
    return path


def load(case):
    """The effective case (every key, as ``vtbrake-run --print-case=resolved``) of a
    case file's path or a case dict.  ValueError with the CLI's message."""
    with tempfile.TemporaryDirectory() as tmp:
        path = _case_file(case, tmp)
        return _call(["--case", path, "--print-case=resolved"], "load_case",
                     None if path == case else path)


def run(case, out=None):
    """Run a case (a path or a dict in the case-file format) as
    ``vtbrake-run --case`` does and return its JSON summary as a dict: the
    ``rail`` block, ``structures``, ``structures_analysis`` and
    ``code_check`` (docs/cases.md).  ``out``: a directory for the --out
    files (bearings.csv, structures_rail.csv, code_check.txt, ...).
    ValueError for a case the CLI refuses, VtbError for a failed run."""
    with tempfile.TemporaryDirectory() as tmp:
        path = _case_file(case, tmp)
        args = ["--case", path]
        if out is not None:
            args += ["--out", os.fspath(out)]
        return _call(args, "run_case", None if path == case else path)


def _columns(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    return {k: [float(r[k]) if r[k] != "" else float("nan") for r in rows] for k in rows[0]}


def read_envelope(out):
    """structures_rail.csv of an --out directory as a dict of columns:
    x_m, stress_max_MPa, stress_min_MPa, additional_max_MPa,
    additional_min_MPa (lists of floats, a value per rail node)."""
    return _columns(os.path.join(os.fspath(out), "structures_rail.csv"))


def read_bearings(out):
    """bearings.csv of an --out directory as a dict of columns (time_s or
    load_shift_m, then a column per bearing in kN)."""
    return _columns(os.path.join(os.fspath(out), "bearings.csv"))
