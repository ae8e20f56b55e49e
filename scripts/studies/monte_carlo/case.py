"""The case function the workers run (vtbrake.sweep(function=peaks_case)).

Imports only the standard library when loaded (numpy and vtbrake inside the
function, in the worker): run.py registers this module with cloudpickle to
be pickled by value, so that Dask workers, local or remote, need neither
scripts/ on their path nor this package.
"""

import array
import time

# The case function the workers run
# ---------------------------------------------------------------------------

#: Where the rail is watched: a point fixed on the 120 m ring, as study 6 of
#: docs/results.md (the wheels pass it once every 120 m of travel).
MONITOR_X = 100.0
LOWPASS_HZ = 500.0


def peaks_case(**case):
    """run_case() of a case with a monitor point, plus the rail's peaks at
    that point, recorded on every step through the package's monitor()
    calls in a step callback (reading does not change the run: the summary
    is run_case()'s, bit for bit), and each wheel's first lock time.

    Adds to the summary: rail_peak_long_acc_m_s2 (largest |longitudinal
    acceleration| as sampled, every step), rail_peak_long_acc_time_s,
    rail_peak_long_acc_lp_m_s2 (the same after a zero-phase brick-wall FFT
    low-pass at 500 Hz, as study 6), rail_peak_long_disp_m,
    rail_peak_vert_disp_m; and first_lock_time_s to each wheel (-1: never)."""
    import numpy as np
    import vtbrake
    from vtbrake import MonitorQuantity as MQ, WheelQuantity as WQ
    o = vtbrake.normalize_case(**case)
    if o["monitor"] is None:
        raise ValueError("peaks_case needs a case with a monitor point")
    acc, disp, vert = array.array("d"), array.array("d"), array.array("d")
    with vtbrake.setup_case(**case) as it:
        mon = it.monitor

        def record(it):
            acc.append(mon(0, MQ.LONGITUDINAL_ACCELERATION))
            disp.append(mon(0, MQ.LONGITUDINAL_DISPLACEMENT))
            vert.append(mon(0, MQ.VERTICAL_DISPLACEMENT))

        it.set_step_callback(record)  # called before every step: the state after the last
        t0 = time.perf_counter()
        it.run_until_stop(o["tmax"])
        wall = time.perf_counter() - t0
        record(it)                    # ... and the state after the last step
        s = it.summary()
        first = it.wheel_values(WQ.FIRST_LOCK_TIME)
        dt = it.dt
    s["wall_time_s"] = wall
    for w, f in zip(s["wheels"], first):
        w["first_lock_time_s"] = f
    a = np.asarray(acc)
    i = int(np.argmax(np.abs(a)))
    spec = np.fft.rfft(a)
    spec[np.fft.rfftfreq(a.size, dt) > LOWPASS_HZ] = 0
    s["rail_peak_long_acc_m_s2"] = float(abs(a[i]))
    s["rail_peak_long_acc_time_s"] = i * dt
    s["rail_peak_long_acc_lp_m_s2"] = float(np.abs(np.fft.irfft(spec, a.size)).max())
    s["rail_peak_long_disp_m"] = float(np.abs(np.asarray(disp)).max())
    s["rail_peak_vert_disp_m"] = float(np.abs(np.asarray(vert)).max())
    return s
