"""Many cases at once: sweep() over a local process pool or a Dask cluster,
and to_frame() for a table of the results.

    import vtbrake
    cases = [dict(torque_knm=7, gradient_permille=5, irregularity="german-low",
                  short_wave=True, seed=s) for s in range(1, 201)]
    results = vtbrake.sweep(cases)                    # local processes, one a core

    from distributed import Client
    with Client("tcp://scheduler:8786") as client:    # or Client(LocalCluster(...))
        results = vtbrake.sweep(cases, client=client, progress=True)

Each case is a dict of run_case() keywords (vtbrake-run's flags with - as _).
The results come back in the order of the cases.  Only the case dicts and
the summaries (plain dicts of floats, ints, bools and strings) cross process
boundaries -- and, with ``function=``, that function (by reference, or by
value through cloudpickle on Dask when it is defined in ``__main__``):
every worker process loads libvtbrake itself, through its own
``import vtbrake``, and builds its own vehicle, track and integrator.  The
same case gives the same bits serially, in the pool and on a cluster (the
library is deterministic and the set-up is the same code everywhere).

A case that fails -- a value the CLI or the library refuses, a run that does
not converge -- gives, in its place, ``{"error": message, "error_type":
exception class name, "case": the case}``; the other cases complete.

Workers that die (a crash, the OOM killer, a node lost): on Dask, the
scheduler reruns the tasks of a lost worker on the others (up to its
``distributed.scheduler.allowed-failures``, default 3, after which the case
gets an error entry with error_type "KilledWorker"); in the local pool, the
cases that were unfinished when a worker died are rerun, each in a fresh
process of its own, up to ``retries`` times, and a case that still kills
its process gets an error entry with error_type "WorkerDied".

Why processes, and why spawn: the binding releases the GIL in every C call,
so threads also run cases in parallel (vtbrake-sweep does that in C); but a
crash in C or a leak would take the caller down with it.  The pool starts its
workers with the "spawn" method: a fresh interpreter that imports vtbrake and
loads libvtbrake itself, instead of fork()ing a process that has the library
(CHOLMOD, its allocator state, possibly threads) already loaded, which is not
safe with threads around and not possible on every platform.  As with any
spawn pool, a script that calls sweep() must guard its top level with
``if __name__ == "__main__":``.

What spawn needs of ``function=``: the workers import it by reference
(module and name), so it must be defined at module level in a file they
can import -- a module on sys.path, or the main script itself when it is
a file.  A function defined in an interactive session, a notebook or a
script read from stdin cannot be found there: each of its cases then
comes back with the worker's own error (``AttributeError: Can't get
attribute 'f' on <module '__mp_main__'>``), not as a dead worker.  A
function that cannot be pickled at all (a lambda, a closure) is a
TypeError before any case runs.  max_workers=1 runs in this process, and
Dask pickles the function by value (cloudpickle), so neither needs it.
"""

import os
import sys
import time as _time

__all__ = ["sweep", "to_frame"]


def _error_entry(exc, case, error_type=None):
    return {"error": str(exc) or repr(exc), "error_type": error_type or type(exc).__name__,
            "case": dict(case)}


def _run_one(function, case):
    """Run one case in the current process: its summary, or its error entry.
    What a worker runs (module-level, so it pickles by reference)."""
    if function is None:
        from .case import run_case as function
    try:
        return function(**case)
    except Exception as e:  # one case's failure must not lose the others
        return _error_entry(e, case)


_SPAWN_HINT = ("(the process pool's workers are fresh interpreters that import function= "
               "by reference: define it at module level in a file they can import -- not in "
               "the __main__ of an interactive session, a notebook or a script read from "
               "stdin -- or run with max_workers=1, or on Dask, which pickles it by value)")


def _run_pickled(blob, case):
    """_run_one with the function pickled by the caller: a worker that
    cannot unpickle it gives the case the worker's own exception (type and
    message) instead of dying with it."""
    import pickle
    try:
        function = pickle.loads(blob) if blob is not None else None
    except Exception as e:
        entry = _error_entry(e, case)
        entry["error"] = "%s %s" % (entry["error"], _SPAWN_HINT)
        return entry
    return _run_one(function, case)


def _pickled(function):
    """The function as the pool's workers get it (None: run_case)."""
    if function is None:
        return None
    import pickle
    try:
        return pickle.dumps(function)
    except Exception as e:
        raise TypeError("sweep(): function=%r cannot be pickled: %s %s"
                        % (function, e, _SPAWN_HINT)) from e


class _SpawnableMain:
    """While the pool starts workers: a __main__ whose __file__ does not
    exist (a script read from stdin has "<stdin>") is hidden from spawn,
    which would otherwise make every worker die running that path
    (FileNotFoundError on its stderr, WorkerDied for every case)."""

    def __enter__(self):
        main = sys.modules.get("__main__")
        path = getattr(main, "__file__", None)
        self.main = None
        if isinstance(path, str) and not os.path.exists(path):
            self.main, self.path = main, path
            del main.__file__
        return self

    def __exit__(self, *exc):
        if self.main is not None:
            self.main.__file__ = self.path
        return False


class _Progress:
    """Counts finished cases: prints done/total, calls on_result."""

    def __init__(self, total, enabled, on_result=None, stream=None):
        self.total, self.done, self.enabled = total, 0, enabled
        self.on_result = on_result
        self.stream = stream if stream is not None else sys.stderr
        self.tty = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        if enabled:
            self._show()

    def _show(self):
        end = "" if self.tty and self.done < self.total else "\n"
        prefix = "\r" if self.tty else ""
        self.stream.write("%s%d/%d%s" % (prefix, self.done, self.total, end))
        self.stream.flush()

    def step(self, index, result):
        self.done += 1
        if self.enabled:
            self._show()
        if self.on_result is not None:
            self.on_result(index, result)


def _out_dir(case):
    """The directory a case writes its histories to (flag keyword out=, or a
    case file's run.out), as an absolute path; None when it writes none."""
    out = case.get("out")
    run = case.get("run")
    if out is None and isinstance(run, dict):
        out = run.get("out")
    if out is None:
        return None
    return os.path.abspath(os.fspath(out))


def _check_cases(cases):
    cases = list(cases)
    writers = {}
    for i, c in enumerate(cases):
        if not isinstance(c, dict):
            raise TypeError("sweep(): case %d is not a dict (run_case() keywords or a "
                            "case-file dict): %r"
                            % (i, c))
        out = _out_dir(c)
        if out is not None:
            if out in writers:
                # the second would overwrite the first's CSV files, silently
                raise ValueError("sweep(): cases %d and %d both write their histories "
                                 "to %s (out / run.out): give each case its own directory"
                                 % (writers[out], i, out))
            writers[out] = i
    return cases


def sweep(cases, client=None, progress=False, retries=2, *, max_workers=None,
          function=None, on_result=None):
    """Run the cases and return their summaries, in input order.

    cases        an iterable of dicts: run_case() keywords (vtbrake-run's
                 flags), or cases in the case-file format (load_case()
                 dicts), alike; each runs as run_case(**case) runs it.
    client       a distributed.Client: every case is one task on its
                 workers.  None: a local process pool (spawn) of max_workers
                 processes.
    progress     True: print "done/total" on stderr as cases finish.
    retries      Dask: passed to client.submit(retries=...) (reruns of a task
                 that raised; a lost worker's tasks are rerun by the
                 scheduler regardless).  Pool: how often a case that was
                 unfinished when a worker died is rerun, each time alone in
                 a fresh process.
    max_workers  the pool's size (default os.cpu_count(), at most one a
                 case); 1 runs the cases one after the other in this process
                 (no pool).  Ignored with a client.
    function     what runs a case, default run_case: any picklable callable
                 f(**case) -> dict (a module-level function, e.g. one that
                 calls setup_case() and records more than the summary).
    on_result    None, or a callable on_result(index, result) called in this
                 process as each case finishes (in the order they finish),
                 e.g. to save results of a long study as they come.

    Cases that write histories (out= or run.out) must name different
    directories (ValueError otherwise, before any case runs).

    A failing case gives {"error", "error_type", "case"} in its place, with
    the type name and message of the exception the worker raised (also when
    the worker could not unpickle function=); see the module docstring for
    crashed workers and for what spawn needs.
    """
    cases = _check_cases(cases)
    bar = _Progress(len(cases), progress, on_result)
    if not cases:
        return []
    if client is not None:
        return _sweep_dask(cases, client, bar, retries, function)
    n = (os.cpu_count() or 1) if max_workers is None else int(max_workers)
    if n < 1:
        raise ValueError("sweep(): max_workers must be >= 1, got %r" % (max_workers,))
    n = min(n, len(cases))
    if n == 1:
        out = []
        for i, c in enumerate(cases):
            out.append(_run_one(function, c))
            bar.step(i, out[-1])
        return out
    blob = _pickled(function)
    with _SpawnableMain():
        return _sweep_pool(cases, n, bar, retries, blob)


# ---------------------------------------------------------------------------
# Dask
# ---------------------------------------------------------------------------

def _sweep_dask(cases, client, bar, retries, function):
    from distributed import as_completed
    token = "%x-%x" % (os.getpid(), _time.monotonic_ns())
    futures = [client.submit(_run_one, function, c, key="vtbrake-case-%s-%d" % (token, i),
                             retries=retries, pure=False)
               for i, c in enumerate(cases)]
    index = {f.key: i for i, f in enumerate(futures)}
    out = [None] * len(cases)
    try:
        for f in as_completed(futures):
            i = index[f.key]
            try:
                out[i] = f.result()
            except Exception as e:  # KilledWorker, a result that did not pickle, ...
                out[i] = _error_entry(e, cases[i])
            bar.step(i, out[i])
    finally:
        # release the tasks on the cluster (cancel those still pending when
        # we leave by an exception, e.g. KeyboardInterrupt)
        client.cancel([f for f in futures if not f.done()])
        for f in futures:
            f.release()
    return out


# ---------------------------------------------------------------------------
# The local process pool
# ---------------------------------------------------------------------------

def _context():
    import multiprocessing
    return multiprocessing.get_context("spawn")


def _sweep_pool(cases, n, bar, retries, function):
    from concurrent.futures import ProcessPoolExecutor, as_completed
    from concurrent.futures.process import BrokenProcessPool
    out = [None] * len(cases)
    unfinished = []
    with ProcessPoolExecutor(max_workers=n, mp_context=_context()) as pool:
        futures = {pool.submit(_run_pickled, function, c): i for i, c in enumerate(cases)}
        for f in as_completed(futures):
            i = futures[f]
            try:
                out[i] = f.result()
            except BrokenProcessPool:
                unfinished.append(i)
                continue
            bar.step(i, out[i])
    if unfinished:
        _rerun_alone(sorted(unfinished), cases, out, n, bar, retries, function)
    return out


def _rerun_alone(todo, cases, out, n, bar, retries, function):
    """Rerun the cases a dead worker left behind, each in a fresh process of
    its own (n at a time), so that a case that kills its process takes no
    other case with it."""
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool
    tries = {i: 0 for i in todo}
    queue = list(todo)
    running = {}
    try:
        while queue or running:
            while queue and len(running) < n:
                i = queue.pop(0)
                tries[i] += 1
                ex = ProcessPoolExecutor(max_workers=1, mp_context=_context())
                running[ex.submit(_run_pickled, function, cases[i])] = (i, ex)
            done, _ = wait(list(running), return_when=FIRST_COMPLETED)
            for f in done:
                i, ex = running.pop(f)
                ex.shutdown(wait=True)
                try:
                    out[i] = f.result()
                except BrokenProcessPool as e:
                    if tries[i] <= retries:
                        queue.append(i)
                        continue
                    out[i] = _error_entry(
                        "the worker process running this case died %d time%s (%s)"
                        % (tries[i], "" if tries[i] == 1 else "s", e), cases[i], "WorkerDied")
                bar.step(i, out[i])
    finally:
        for f, (i, ex) in running.items():
            ex.shutdown(wait=True, cancel_futures=True)


# ---------------------------------------------------------------------------
# A table
# ---------------------------------------------------------------------------

_LISTS = (("wheels", "wheel"), ("couplers", "coupler"), ("car_summary", "car"))


def _flat(result, prefix=""):
    row = {}
    for k, v in result.items():
        if k == "case" and isinstance(v, dict):
            continue
        for list_key, stem in _LISTS:
            if k == list_key:
                for j, item in enumerate(v):
                    number = item.get(stem, j + 1)
                    for field, value in item.items():
                        if field != stem:
                            row["%s%s%d_%s" % (prefix, stem, number, field)] = value
                break
        else:
            row[prefix + k] = v
    return row


def to_frame(results, cases=None):
    """A pandas DataFrame of sweep() results, one row a case.

    Scalars keep their keys; the per-wheel fields are flattened to
    ``wheel1_max_vertical_force_N``, ``wheel1_locked_time_s``, ... (``wheelK_car``
    in a train), the per-coupler ones to ``coupler1_max_tension_N``, ..., the
    train's car_summary to ``car1_distance_m``, ...  An error entry gives a
    row with ``error`` and ``error_type`` (NaN elsewhere) and its case's
    keywords as ``case_<name>`` columns.  ``cases`` (the list given to
    sweep()) adds the keywords of every case as ``case_<name>`` columns, in
    front.  Needs pandas (ImportError otherwise).

    to_frame(history) with what Integrator.history() returns gives its
    time-indexed frame (History.to_frame()).

    Index bases: the numbers in these column names are the JSON's (from 1:
    wheel1_ is the wheel of index 0), see the package docstring.
    """
    if hasattr(results, "to_frame") and isinstance(results, dict):  # a History
        return results.to_frame()
    try:
        import pandas as pd
    except ImportError as e:
        raise ImportError("vtbrake.to_frame() needs pandas (Debian: python3-pandas)") from e
    results = list(results)
    if cases is not None:
        cases = list(cases)
        if len(cases) != len(results):
            raise ValueError("to_frame(): %d results but %d cases" % (len(results), len(cases)))
    rows = []
    for i, r in enumerate(results):
        row = {}
        case = cases[i] if cases is not None else r.get("case")
        if isinstance(case, dict):
            row.update({"case_" + k.replace("-", "_"): v for k, v in case.items()})
        row.update(_flat(r))
        rows.append(row)
    return pd.DataFrame(rows)
