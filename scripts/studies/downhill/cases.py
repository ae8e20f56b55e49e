"""The downhill study's runs: the integrator of a case, one descent holding
speed, one emergency stop, and the adhesion-limit bound of a stop."""

import math
import time

import vtbrake

#: Bulk temperature limit of the discs for the study, C (assumed; see
#: docs/downhill.md: a lumped model gives the bulk, the friction surface
#: runs hotter).
LIMIT_C = 400.0
KELVIN = 273.15
DT = 2e-4


def integrator(gradient, kmh, wet, torque=0.0, dt=DT):
    trk = vtbrake.Track("circular", length=120.0, gradient=gradient)
    con = vtbrake.Contact(surface="wet" if wet else "dry")
    it = vtbrake.Integrator(vtbrake.Vehicle(), trk, con, speed=kmh / 3.6, torque=torque)
    it.set_option("dt", dt)
    trk.close()
    con.close()
    return it


def descent(args):
    """One 30 km hold: rows (x_km, t, v_kmh, torque per wheel, T per wheel C)."""
    gradient, kmh, wet, length, dt = args
    it = integrator(gradient, kmh, wet, dt=dt)
    it.update_brake(hold_speed=kmh / 3.6, heat=1, wsp=1 if wet else 0)
    it.init()
    rows, t0 = [], time.time()
    every = int(round(0.5 / dt))  # 0.5 s
    while True:
        x = it.get("distance")
        rows.append([x / 1e3, it.get("time"), 3.6 * it.get("speed")] +
                    it.wheel_values("torque").tolist() +
                    [T - KELVIN for T in it.wheel_brake_values("disc_temperature").tolist()])
        if x >= length:
            break
        it.step(every)
    out = {
        "case": "%s %g per mille %g km/h" % ("wet+WSP" if wet else "dry", gradient, kmh),
        "dt": dt, "length": length, "gradient": gradient, "kmh": kmh, "wet": wet, "rows": rows,
        "error_max_kmh": 3.6 * it.car_brake(0, "hold_error_max"),
        "settle_s": it.car_brake(0, "hold_settle_time"),
        "mean_torque": sum(it.wheel_brake_values("mean_torque")) / 4.0,
        "brake_energy_MJ": sum(it.wheel_brake_values("brake_energy")) / 1e6,
        "T_max_C": max(it.wheel_brake_values("disc_temperature_max")) - KELVIN,
        "dumps": sum(it.wheel_brake_values("wsp_dumps")),
        "h": it.wheel_brake(0, "convection"),
        "C": it.wheel_brake(0, "heat_capacity"),
        "heat_in": it.wheel_brake(0, "heat_input"),
        "stored": it.wheel_brake(0, "heat_stored"),
        "convected": it.wheel_brake(0, "heat_convected"),
        "radiated": it.wheel_brake(0, "heat_radiated"),
        "wall_s": time.time() - t0,
    }
    # where the limit is crossed: on the run, else from the balance of
    # power and convection at the end (radiation left out: a lower bound
    # on the distance)
    crossed = [r[0] for r in rows if max(r[7:11]) >= LIMIT_C]
    out["limit_km"] = crossed[0] if crossed else None
    P = 0.9 * out["mean_torque"] * kmh / 3.6 / 0.46  # W into one wheel's discs
    hA = out["h"] * 2.0 * 2.0 * 2.0 * math.pi * (0.32 ** 2 - 0.19 ** 2)
    out["T_inf_C"] = 20.0 + P / hA
    tau = out["C"] / hA
    if out["limit_km"] is None and out["T_inf_C"] > LIMIT_C:
        t_cross = -tau * math.log(1.0 - (LIMIT_C - 20.0) / (P / hA))
        out["limit_km_estimate"] = t_cross * kmh / 3.6 / 1e3
    else:
        out["limit_km_estimate"] = None
    out["tau_s"] = tau
    it.close()
    return out


def emergency(args):
    """An emergency stop: rows (t, x, v, slip per wheel, torque per wheel)."""
    wsp, gradient, kmh, torque = args
    it = integrator(gradient, kmh, True, torque)
    it.update_brake(wsp=1 if wsp else 0)
    it.init()
    rows = []
    while not it.get("stopped") and it.get("time") < 150.0:
        rows.append([it.get("time"), it.get("distance"), 3.6 * it.get("speed")] +
                    it.wheel_values("slip_velocity").tolist() + it.wheel_values("torque").tolist())
        it.step(25)
    s = it.summary()
    out = {"wsp": wsp, "rows": rows, "distance": s["braking_distance_m"],
           "time": s["braking_time_s"],
           "locked": [w["locked_time_s"] for w in s["wheels"]],
           "dumps": sum(it.wheel_brake_values("wsp_dumps")) if wsp else 0}
    it.close()
    return out


def adhesion_bound(gradient, kmh, torque):
    """The adhesion-limit stop on a wet rail, as tests/physics/test_wsp.c
    derives it (every wheel at its Polach peak; loads 0.7..1.3 static)."""
    con = vtbrake.Contact(surface="wet")
    M = vtbrake.Vehicle().total_mass
    g, i, Jw, Rw = 9.81, gradient / 1000.0, 92.0, 0.46
    P0 = M * g / 4.0
    a_brake = (4 * torque / Rw - M * g * i) / (M + 4 * Jw / Rw ** 2)
    v0, n, s = kmh / 3.6, 200, 0.0
    for j in range(n):
        v = v0 * (j + 0.5) / n
        mu = 0.0
        for f in range(13):
            P = (0.7 + 0.05 * f) * P0
            for q in range(600):
                cr = 10 ** (-5 + 5 * q / 600)
                F, _ = con.polach_force(P, cr, cr * max(v, 0.1))
                mu = max(mu, F / P)
        a = min(g * (mu - i), a_brake)
        s += v * (v0 / n) / a
    con.close()
    return s
