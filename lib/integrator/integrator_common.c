/*
 * What the integrator's rooms share, below all of them: where a body is
 * along the track, the grade forces on it, the train's brake application
 * and the check that a run is prepared.  It calls nothing of the
 * integrator's own.
 */
#include <math.h>

#include "integrator_impl.h"
#include "track.h"

double vtbi_body_chainage(const struct vtbi_car *car, int dof)
{
    double x0 = car->x0, lc = car->vp.veh[VTB_VEHICLE_LC];
    const double *q = car->vs.q;
    if (dof == DOF_XC) return x0 + q[DOF_XC];
    if (dof == DOF_XT1) return x0 + lc + q[DOF_XT1];
    if (dof == DOF_XT2) return x0 - lc + q[DOF_XT2];
    int k = (dof - DOF_W0) / 3;
    return x0 + car->vp.wheel_offset[k] + q[dof];
}

/* The gradient under body b at chainage x: the segment it was last found
 * on while x stays inside it (the track's copy never changes, so the
 * segment holds), else the profile's, which becomes the body's. */
static inline double body_gradient(const vtb_integrator *it, struct vtbi_vehicle_state *vs, int b,
                                   double x)
{
    if (vs->grade_lo[b] <= x && x < vs->grade_hi[b]) return vs->grade_permille[b];
    vs->grade_permille[b] = vtb_gradient_segment(it->tp.track, x, &vs->hint_grad[3 * b + 2],
                                                 &vs->grade_lo[b], &vs->grade_hi[b]);
    return vs->grade_permille[b];
}

void vtbi_grade_forces_x(const vtb_integrator *it, struct vtbi_car *car, double *fx)
{
    for (int b = 0; b < VTBI_BODIES; ++b) {
        const double x = vtbi_body_chainage(car, 3 * b + 2);
        fx[b] = car->vp.mass_diag[3 * b + 2] * G_ACC * body_gradient(it, &car->vs, b, x) / 1000.0;
    }
}

void vtbi_grade_forces(const vtb_integrator *it, struct vtbi_car *car, double *f)
{
    double fx[VTBI_BODIES];
    vtbi_grade_forces_x(it, car, fx);
    for (int b = 0; b < VTBI_BODIES; ++b) {
        f[3 * b] = f[3 * b + 1] = 0.0;
        f[3 * b + 2] = fx[b];
    }
}

double vtbi_running_resistance(const vtb_integrator *it, const struct vtbi_car *car, double v,
                               double dt)
{
    const double *p = car->vp.veh;
    double A = p[VTB_VEHICLE_DAVIS_A], B = p[VTB_VEHICLE_DAVIS_B], C = p[VTB_VEHICLE_DAVIS_C];
    if (car->index == 0) C += it->opt[VTB_OPT_DAVIS_LEAD_C];
    if ((A == 0.0 && B == 0.0 && C == 0.0) || v == 0.0) return 0.0;
    const double s = fabs(v);
    if (C != 0.0) C *= vtb_track_tunnel_factor(&it->tp.track->zones, vtbi_body_chainage(car, DOF_XC));
    /* the half vehicle on one rail carries half the car's resistance */
    double R = 0.5 * (A + B * s + C * s * s);
    /* no creeping backwards: the resistance alone never reverses the car
     * body within a step (this only acts below R dt / mc, ~1e-5 m/s) */
    const double cap = car->vp.mass_diag[DOF_XC] * s / dt;
    if (R > cap) R = cap;
    return v > 0.0 ? R : -R;
}

/* The train's brake application: distances and times count from here. */
void vtbi_apply_train_brake(vtb_integrator *it, double v, double t)
{
    it->run.braking = 1;
    it->run.x_brake = it->cars[0].vs.q[DOF_XC];
    it->run.v_brake = v;
    it->run.t_brake_actual = t;
    for (int c = 0; c < it->n_cars; ++c) it->cars[c].x_brake = it->cars[c].vs.q[DOF_XC];
}

int vtbi_check_prepared(const vtb_integrator *it)
{
    if (!it->prepared)
        return vtb_fail(it->err, VTB_E_STATE,
                        "the integrator is not prepared: call vtb_integrator_init() or step");
    return VTB_OK;
}
