#!/usr/bin/env python3
"""check_docs.py - every checked figure of the docs against the command that prints it.

    scripts/check_docs.py [--build build] [--list] [--only NAME,...] [FILE...]

Without FILE it reads README.md, NEWS and every docs/*.md.  The markers are
HTML comments (invisible when the Markdown is rendered), on the line of
the figure (never at the start of a line inside a paragraph or a list item:
there a comment ends the paragraph), and greppable as `<!-- cmd `, `<!-- fig `, `<!-- out `, `<!-- ok `
(never read inside `code`, where a page may quote them):

    <!-- cmd NAME: COMMAND -->
        names a command.  COMMAND runs once per check, with bash, from the
        source tree's root ($ROOT), with $BUILD the build tree (absolute),
        PYTHONPATH=$BUILD/python and $PY a python3 with numpy; its stdout
        (stderr too with `2>&1`) is what the figures of NAME are read from.
        Names are global: a page may use a command another page defines.

    ... 409.712 m<!-- fig NAME /REGEX/ [xSCALE] [cell=N] --> ...
        the last k numbers written before the marker on its line (outside
        `code` and link targets) are the documented figures, k being REGEX's
        number of groups (1 without groups, the whole match); with cell=N
        (a marker after a table row's last `|`), the first k numbers of the
        row from its N-th cell on.  A number after "wheel", "car",
        "coupler", "section", "issue", "study", "stage", "round", "mode" is a
        label (wheel 4), not a figure.  REGEX (Python syntax) is searched in
        NAME's output; its groups, times SCALE if given (x1e-3: N -> kN),
        are the measured figures.  A documented figure passes when the
        measured one, rounded to the digits written, reads the same
        (409.7123 passes 409.712 and 409.7; 0.000722 passes 7.22e-4).
        In a table row put the marker after the row's last `|` (a `|` in a
        regex would split the cells otherwise).

    <!-- out NAME [skip=/REGEX/] -->
    ```
    the lines of a fenced block
    ```
        the fenced block that follows must appear in NAME's output as
        consecutive lines (trailing blanks ignored); the text skip=
        matches (e.g. the wall times of a line) is taken out of both sides
        before they are compared.

    <!-- ok NAME -->
        NAME must exit with status 0 (e.g. a generated page rewritten from
        its committed data and compared with the page: no hand edits).

Timings are never checked: they are written as measurements, with machine
and date, beside the command that measures them.

Exits 1 when a figure drifted (printing file:line, documented, measured, the
command), 2 when a marker is malformed or a command fails, 0 otherwise; the
last line is "check_docs: N figures, M output blocks and K page checks from C
commands in F files: ...", after one line per file with its counts (and,
with --times, each command's wall time).
"""

import argparse
import glob
import os
import re
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

CMD_RE = re.compile(r"<!--\s*cmd\s+([A-Za-z0-9_.-]+)\s*:\s*(.*?)\s*-->")
FIG_RE = re.compile(r"<!--\s*fig\s+([A-Za-z0-9_.-]+)\s+/(.*?)/\s*(?:x([-+0-9.eE]+)\s*)?(?:cell=(\d+)\s*)?-->")
OUT_RE = re.compile(r"<!--\s*out\s+([A-Za-z0-9_.-]+)\s*(?:skip=/(.*?)/)?\s*-->")
#: a number after these words is a label (wheel 4, section 8), not a figure
LABEL_RE = re.compile(r"\b(wheels?|cars?|couplers?|sections?|issues?|study|studies|stage|round|Fig\.|"
                      r"libvtbrake|VTBRAKE_|mode)\s*(\d+(?:\.\d+)*)")
OK_RE = re.compile(r"<!--\s*ok\s+([A-Za-z0-9_.-]+)\s*-->")
ANY_RE = re.compile(r"<!--\s*(cmd|fig|out|ok)\s")
NUM_RE = re.compile(r"(?<![\w.^])[-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?(?![\w])|(?<![\w.])[-+]?\.\d+")
#: a number as a program prints it
MNUM_RE = re.compile(r"[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?")


class Marker:
    def __init__(self, path, line, kind, name, arg=None, scale=None, text=None, block=None):
        self.path, self.line, self.kind, self.name = path, line, kind, name
        self.arg, self.scale, self.text, self.block = arg, scale, text, block

    def where(self):
        return f"{os.path.relpath(self.path, ROOT)}:{self.line}"


def parse(path, commands, markers, errors):
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    i = 0
    while i < len(lines):
        # markers are not read inside `code` (a page may quote their syntax);
        # the blanks keep the positions
        line = re.sub(r"`[^`\n]*`", lambda c: " " * len(c.group(0)), lines[i])
        raw = lines[i]
        lineno = i + 1
        found = False
        for m in CMD_RE.finditer(line):
            found = True
            name = m.group(1)
            if name in commands and commands[name][0] != m.group(2):
                errors.append(f"{path}:{lineno}: command {name} defined twice, differently "
                              f"(first at {commands[name][1]})")
            commands.setdefault(name, (m.group(2), f"{os.path.relpath(path, ROOT)}:{lineno}"))
        for m in FIG_RE.finditer(line):
            found = True
            before = raw[:m.start()]
            before = re.sub(r"<!--.*?-->", " ", before)  # earlier markers on the line
            before = re.sub(r"\]\([^)]*\)", "]", before)  # link targets
            before = re.sub(r"`[^`]*`", " ", before)  # code: flags, names
            if m.group(4):  # the figures are the first ones of a table cell
                cells = before.strip().strip("|").split("|")
                n = int(m.group(4))
                if n > len(cells):
                    errors.append(f"{path}:{lineno}: cell={n}, but the row has {len(cells)} cells")
                    continue
                before = "\0" + "|".join(cells[n - 1:])
            before = LABEL_RE.sub(r"\1 #", before)
            markers.append(Marker(path, lineno, "fig", m.group(1), m.group(2),
                                  float(m.group(3)) if m.group(3) else None, before))
        for m in OK_RE.finditer(line):
            found = True
            markers.append(Marker(path, lineno, "ok", m.group(1)))
        m = OUT_RE.search(line)
        if m:
            found = True
            j = i + 1
            while j < len(lines) and not lines[j].strip():
                j += 1
            if j >= len(lines) or not lines[j].lstrip().startswith("```"):
                errors.append(f"{path}:{lineno}: <!-- out {m.group(1)} --> is not followed by a fenced block")
            else:
                fence = lines[j].lstrip()[:3]
                k = j + 1
                while k < len(lines) and not lines[k].lstrip().startswith(fence):
                    k += 1
                markers.append(Marker(path, lineno, "out", m.group(1), m.group(2), block=lines[j + 1:k]))
                i = k
        if not found and ANY_RE.search(line):
            errors.append(f"{path}:{lineno}: malformed marker: {raw.strip()}")
        i += 1


def decimals_of(s):
    """The rounding a documented figure states: ('f', decimals) or ('e', significant)."""
    s = s.lstrip("+-")
    if "e" in s or "E" in s:
        mant = re.split("[eE]", s)[0]
        return ("e", len(mant.replace(".", "").lstrip("0")) or 1)
    return ("f", len(s.split(".")[1]) if "." in s else 0)


def same(documented, measured):
    """Does the measured value, rounded as the documented figure is, read the same?"""
    kind, n = decimals_of(documented)
    d = float(documented)
    if kind == "e":
        return f"{measured:.{n - 1}e}" == f"{d:.{n - 1}e}"
    # within half a unit of the last digit written, a tie either way (a
    # source already rounded, 1.4925, reads 1.492 or 1.493)
    return abs(measured - d) <= 0.5 * 10.0 ** -n * (1 + 1e-9) + 1e-15 * abs(d)


def python_with_numpy():
    """A python3 that imports numpy (the first python3 on PATH may be a pyenv
    or venv one without it), as scripts/studies.sh picks it."""
    for cand in (sys.executable, "python3", "/usr/bin/python3"):
        try:
            if subprocess.run([cand, "-c", "import numpy"], capture_output=True).returncode == 0:
                return cand
        except OSError:
            pass
    return "python3"


def run_command(name, cmd, build, cache, timeout):
    if name in cache:
        return cache[name]
    env = dict(os.environ)
    env["BUILD"] = build
    env["ROOT"] = ROOT
    env.setdefault("PY", python_with_numpy())
    env["PYTHONPATH"] = os.path.join(build, "python") + (":" + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    t0 = time.monotonic()
    p = subprocess.run(["bash", "-c", "set -o pipefail; " + cmd], cwd=ROOT, env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=timeout)
    cache[name] = (p.returncode, p.stdout, p.stderr, time.monotonic() - t0)
    return cache[name]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 epilog=__doc__.split("\n\n", 2)[2],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build", help="the meson build tree (build)")
    ap.add_argument("--list", action="store_true", help="list the commands and markers, run nothing")
    ap.add_argument("--only", default="", help="check only the figures of these commands (comma-separated)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                    help="commands run at once (os.cpu_count())")
    ap.add_argument("--times", action="store_true", help="print each command's wall time, slowest first")
    ap.add_argument("--timeout", type=float, default=300.0, help="seconds a command may take (300)")
    ap.add_argument("files", nargs="*")
    args = ap.parse_args(argv)
    build = os.path.abspath(args.build)

    default = ([os.path.join(ROOT, "README.md"), os.path.join(ROOT, "NEWS")] +
               sorted(glob.glob(os.path.join(ROOT, "docs", "*.md"))))
    files = [os.path.abspath(f) for f in args.files] or default
    commands, markers, errors = {}, [], []
    for path in files:
        parse(path, commands, markers, errors)
    # the commands of the other pages too (names are global): a page may use
    # a command another page defines
    for path in default:
        if path not in files:
            parse(path, commands, [], [])
    for mk in markers:
        if mk.name not in commands:
            errors.append(f"{mk.where()}: unknown command {mk.name}")
        elif mk.kind == "fig":
            try:
                k = re.compile(mk.arg, re.M).groups or 1
            except re.error as e:
                errors.append(f"{mk.where()}: bad regex /{mk.arg}/: {e}")
                continue
            if len(NUM_RE.findall(mk.text)) < k:
                errors.append(f"{mk.where()}: {k} figure(s) expected before the marker, found "
                              f"{len(NUM_RE.findall(mk.text))}")
    if args.only:
        keep = set(args.only.split(","))
        markers = [mk for mk in markers if mk.name in keep]
    if args.list:
        for name, (cmd, where) in sorted(commands.items()):
            n = sum(1 for mk in markers if mk.name == name)
            print(f"{name:24s} {n:3d} markers  ({where}) {cmd}")
        print("\n".join(errors))
        return 2 if errors else 0
    if errors:
        print("\n".join(errors))
        print(f"check_docs: {len(errors)} malformed markers")
        return 2

    cache, drifted, failed, nfig, nout, nok = {}, 0, 0, 0, 0, 0
    per_file = {}  # path -> [figures, output blocks, page checks]
    used = sorted({mk.name for mk in markers})
    t_start = time.monotonic()
    from concurrent.futures import ThreadPoolExecutor
    with ThreadPoolExecutor(max(1, args.jobs)) as pool:
        list(pool.map(lambda n: run_command(n, commands[n][0], build, cache, args.timeout), used))
    for name in used:
        rc, out, err, secs = cache[name]
        if rc != 0:
            failed += 1
            print(f"{commands[name][1]}: command {name} failed (exit {rc}): {commands[name][0]}")
            print("  " + "\n  ".join((err or out).strip().split("\n")[-8:]))
    for mk in markers:
        rc, out, err, secs = cache[mk.name]
        if rc != 0:
            continue
        if mk.kind == "fig":
            rx = re.compile(mk.arg, re.M)
            m = rx.search(out)
            k = rx.groups or 1
            nums = NUM_RE.findall(mk.text)
            documented = nums[:k] if mk.text.startswith("\0") else nums[-k:]
            nfig += k
            per_file.setdefault(mk.path, [0, 0, 0])[0] += k
            if not m:
                drifted += 1
                print(f"{mk.where()}: documented {' / '.join(documented)}, measured: /{mk.arg}/ "
                      f"not found in the output of {mk.name} ({commands[mk.name][0]})")
                continue
            got = m.groups() if rx.groups else (m.group(0),)
            for d, g in zip(documented, got):
                gm = MNUM_RE.search(g or "")
                if not gm:
                    drifted += 1
                    print(f"{mk.where()}: documented {d}, measured '{g}' is not a number ({mk.name})")
                    continue
                v = float(gm.group(0)) * (mk.scale if mk.scale is not None else 1.0)
                if not same(d, v):
                    drifted += 1
                    print(f"{mk.where()}: documented {d}, measured {v:.12g}  ({mk.name}: {commands[mk.name][0]})")
        elif mk.kind == "ok":
            nok += 1  # the command succeeded (a failure is reported above)
            per_file.setdefault(mk.path, [0, 0, 0])[2] += 1
        else:
            nout += 1
            per_file.setdefault(mk.path, [0, 0, 0])[1] += 1
            skip = re.compile(mk.arg) if mk.arg else None

            def keep(lines):
                return [(skip.sub("", l) if skip else l).rstrip() for l in lines]

            want = keep(mk.block)
            have = keep(out.split("\n"))
            ok = any(have[s:s + len(want)] == want for s in range(len(have) - len(want) + 1))
            if not ok:
                drifted += 1
                print(f"{mk.where()}: the output block differs from what {mk.name} prints "
                      f"({commands[mk.name][0]}); documented, then measured:")
                import difflib
                best = max(range(max(1, len(have) - len(want) + 1)),
                           key=lambda s: difflib.SequenceMatcher(None, want, have[s:s + len(want)]).ratio())
                for line in difflib.unified_diff(want, have[best:best + len(want)], "documented", "measured",
                                                 lineterm="", n=0):
                    print("  " + line)
    nfiles = len({mk.path for mk in markers})
    for path in sorted(per_file, key=lambda p: os.path.relpath(p, ROOT)):
        f, o, k = per_file[path]
        print(f"  {os.path.relpath(path, ROOT):24s} {f:4d} figures, {o} output blocks, {k} page checks")
    if args.times:
        for name in sorted(used, key=lambda n: -cache[n][3]):
            print(f"  {cache[name][3]:6.1f} s  {name}")
    print(f"check_docs: {nfig} figures, {nout} output blocks and {nok} page checks from {len(used)} commands in "
          f"{nfiles} files: {drifted} drifted, {failed} commands failed "
          f"({time.monotonic() - t_start:.0f} s)")
    return 2 if failed else (1 if drifted else 0)


if __name__ == "__main__":
    sys.exit(main())
