/*
 * The torque each wheel gets for a step (vtbrake.h, "Brake control";
 * docs/downhill.md): the demand (the speed-holding controller's while it
 * holds, else the host's target times the brake ramp), scaled by the
 * wheel slide protection and by the brake fade.  Runs at the start of a
 * step, after the host's step callback, on the state of the last
 * completed step.
 */
#include <math.h>
#include <string.h>

#include "integrator_impl.h"

/* The car's along-track gravity force, N: m g i / 1000 on every body. */
static double car_grade_force(const vtb_integrator *it, struct vtbi_car *car)
{
    double f = 0.0;
    for (int i = DOF_XC; i < ND; i += 3)
        f += car->vp.mass_diag[i] * G_ACC *
             vtb_gradient_at(it->tp.track, vtbi_body_chainage(car, i), &car->brake.hint_grad[i]) /
             1000.0;
    return f;
}

/* Settling (VTB_BRAKE_HOLD_SETTLE_BAND): the first interval of
 * SETTLE_TIME with |e| within the band; then the largest |e|. */
static void track_settling(const double *p, struct vtbi_brake_car *bc, double e, double t)
{
    double ae = fabs(e);
    if (bc->settled) {
        if (ae > bc->error_max) bc->error_max = ae;
        return;
    }
    if (ae > p[VTB_BRAKE_HOLD_SETTLE_BAND]) {
        bc->window_start = -1.0;
        return;
    }
    if (bc->window_start < 0.0) {
        bc->window_start = t;
        bc->window_max = ae;
    } else if (ae > bc->window_max) {
        bc->window_max = ae;
    }
    if (t - bc->window_start >= p[VTB_BRAKE_HOLD_SETTLE_TIME]) {
        bc->settled = 1;
        bc->settle_time = bc->window_start;
        bc->error_max = bc->window_max;
    }
}

/* The PI controller of one car: feed-forward of the grade, proportional
 * and integral parts, clamped to [0, T_max]; the integral is held while
 * the output is saturated in the direction the error pushes it. */
static void hold_step(const vtb_integrator *it, struct vtbi_car *car, double dt)
{
    const double *p = it->bp.p;
    struct vtbi_brake_car *bc = &car->brake;
    const double Rw = car->vp.veh[VTB_VEHICLE_RW], t_max = p[VTB_BRAKE_HOLD_TORQUE_MAX];
    const double e = car->vs.qd[DOF_XC] - p[VTB_BRAKE_HOLD_SPEED];
    bc->grade_force = car_grade_force(it, car);
    bc->feedforward = p[VTB_BRAKE_HOLD_FEEDFORWARD] != 0.0
                          ? fmax(0.0, bc->grade_force) * Rw / VTB_CAR_WHEELS
                          : 0.0;
    bc->error = e;
    double u = bc->feedforward + p[VTB_BRAKE_HOLD_KP] * e + bc->integral;
    int pushes_out = (u >= t_max && e > 0.0) || (u <= 0.0 && e < 0.0);
    if (!pushes_out) {
        bc->integral += p[VTB_BRAKE_HOLD_KI] * e * dt;
        bc->integral = fmin(t_max, fmax(-t_max, bc->integral));
        u = bc->feedforward + p[VTB_BRAKE_HOLD_KP] * e + bc->integral;
    }
    bc->torque = fmin(t_max, fmax(0.0, u));
    track_settling(p, bc, e, it->run.t);
}

/* One wheel's slide protection for the step: its state and the share of
 * the demand it lets through (docs/downhill.md, section 2). */
static void wsp_step(const vtb_integrator *it, struct vtbi_car *car, int k, double dt)
{
    const double *p = it->bp.p;
    struct vtbi_wsp_wheel *w = &car->brake.wsp[k];
    const double Rw = car->vp.veh[VTB_VEHICLE_RW];
    const double v = car->vs.qd[DOF_XC], om = car->vs.qd[DOF_PHI(k)];
    const double slip = v - Rw * om;
    /* the wheel's circumferential deceleration over the last step, beyond
     * the car body's, low-pass filtered as a speed sensor's signal is */
    double a_raw = Rw * (w->spin_prev - om) / dt + car->vs.qdd[DOF_XC];
    w->spin_prev = om;
    w->decel_filt += (a_raw - w->decel_filt) * dt / (p[VTB_BRAKE_WSP_FILTER] + dt);
    const double a = w->decel_filt;
    const double s_dump = p[VTB_BRAKE_WSP_SLIP_ABS] + p[VTB_BRAKE_WSP_SLIP_REL] * fabs(v);
    const double s_low = p[VTB_BRAKE_WSP_DECEL_SLIP] * s_dump;
    int state;
    if (w->locked_out || v < p[VTB_BRAKE_WSP_MIN_SPEED]) {
        state = w->factor < 1.0 ? WSP_REAPPLY : WSP_IDLE;
    } else {
        int recovering = a < -p[VTB_BRAKE_WSP_REACCEL];
        int sliding = slip > s_dump || (a > p[VTB_BRAKE_WSP_DECEL] && slip > s_low);
        if (sliding && !recovering) state = WSP_DUMP;
        else if (recovering && w->factor < 1.0) state = WSP_HOLD;
        else state = w->factor < 1.0 ? WSP_REAPPLY : WSP_IDLE;
    }
    if (state == WSP_DUMP) {
        if (w->state != WSP_DUMP) w->dumps++;
        w->factor = fmax(0.0, w->factor - p[VTB_BRAKE_WSP_DUMP_RATE] * dt);
        w->dump_time += dt;
    } else if (state == WSP_REAPPLY) {
        w->factor = fmin(1.0, w->factor + p[VTB_BRAKE_WSP_REAPPLY_RATE] * dt);
    }
    /* the watchdog: dumping and holding without a reapplication between */
    if (state == WSP_DUMP || state == WSP_HOLD) {
        w->not_applied += dt;
        if (w->not_applied > p[VTB_BRAKE_WSP_WATCHDOG]) w->locked_out = 1;
    } else {
        w->not_applied = 0.0;
    }
    w->state = w->locked_out ? WSP_LOCKED_OUT : state;
}

/* The controller's torque at the start, before any error was integrated. */
static double hold_initial_torque(const vtb_integrator *it, struct vtbi_car *car)
{
    const double *p = it->bp.p;
    const double Rw = car->vp.veh[VTB_VEHICLE_RW];
    double ff = p[VTB_BRAKE_HOLD_FEEDFORWARD] != 0.0
                    ? fmax(0.0, car_grade_force(it, car)) * Rw / VTB_CAR_WHEELS
                    : 0.0;
    double u = ff + p[VTB_BRAKE_HOLD_KP] * (car->vs.qd[DOF_XC] - p[VTB_BRAKE_HOLD_SPEED]);
    return fmin(p[VTB_BRAKE_HOLD_TORQUE_MAX], fmax(0.0, u));
}

void vtbi_brake_init(vtb_integrator *it)
{
    const double *p = it->bp.p;
    it->bp.hold_ended = 0;
    for (int c = 0; c < it->n_cars; ++c) memset(&it->cars[c].brake, 0, sizeof it->cars[c].brake);
    vtbi_heat_init(it);
    const int polach = it->law == VTB_CONTACT_POLACH;
    const int hold = polach && p[VTB_BRAKE_HOLD_SPEED] > 0.0;
    const int fade = polach && p[VTB_BRAKE_HEAT] != 0.0 && p[VTB_BRAKE_HEAT_FADE] > 0.0;
    for (int c = 0; c < it->n_cars; ++c) {
        struct vtbi_car *car = &it->cars[c];
        struct vtbi_brake_car *bc = &car->brake;
        bc->window_start = -1.0;
        bc->settle_time = -1.0;
        const double T_hold = hold ? hold_initial_torque(it, car) : 0.0;
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            struct vtbi_disc *d = &bc->disc[k];
            struct wheel_state *w = &car->vs.w[k];
            bc->wsp[k].factor = 1.0;
            bc->wsp[k].spin_prev = car->vs.qd[DOF_PHI(k)];
            d->demand = hold ? T_hold : w->torque;
            d->fade = fade ? vtbi_heat_fade(&it->bp, d->T) : 1.0;
            if (hold || fade) {
                /* the brake acting at the start is the controller's (and
                 * faded): the initial state's spin accelerations with it,
                 * as integrator_init.c sets them (no creep force yet) */
                w->torque = d->demand * d->fade;
                car->vs.qdd[DOF_PHI(k)] = -w->torque / car->vp.mass_diag[DOF_PHI(k)];
            }
        }
    }
}

void vtbi_brake_begin(vtb_integrator *it, const struct vtbi_step *st)
{
    const double *p = it->bp.p;
    const double dt = st->dt;
    const int polach = it->law == VTB_CONTACT_POLACH;
    const int wsp = polach && p[VTB_BRAKE_WSP] != 0.0;
    const int fade = p[VTB_BRAKE_HEAT] != 0.0 && p[VTB_BRAKE_HEAT_FADE] > 0.0;
    if (polach && p[VTB_BRAKE_HOLD_SPEED] > 0.0 && !it->bp.hold_ended) {
        double end_t = p[VTB_BRAKE_HOLD_END_TIME], end_x = p[VTB_BRAKE_HOLD_END_DISTANCE];
        if ((end_t > 0.0 && it->run.t >= end_t) ||
            (end_x > 0.0 && it->cars[0].vs.q[DOF_XC] >= end_x))
            it->bp.hold_ended = 1;
    }
    const int hold = polach && p[VTB_BRAKE_HOLD_SPEED] > 0.0 && !it->bp.hold_ended;
    for (int c = 0; c < it->n_cars; ++c) {
        struct vtbi_car *car = &it->cars[c];
        struct vtbi_car_step *cs = &it->car_steps[c];
        struct vtbi_brake_car *bc = &car->brake;
        bc->hold_active = hold;
        if (hold) hold_step(it, car, dt);
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            struct vtbi_disc *d = &bc->disc[k];
            struct vtbi_wsp_wheel *w = &bc->wsp[k];
            d->demand = hold ? bc->torque : cs->torque[k];
            if (wsp) {
                wsp_step(it, car, k, dt);
            } else {
                w->factor = 1.0;
                w->state = WSP_IDLE;
                w->spin_prev = car->vs.qd[DOF_PHI(k)];
            }
            d->fade = fade ? vtbi_heat_fade(&it->bp, d->T) : 1.0;
            /* with all three off the torque stays the host's, bit for bit */
            if (hold || wsp || fade) cs->torque[k] = d->demand * w->factor * d->fade;
        }
    }
}
