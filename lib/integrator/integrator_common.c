/*
 * What the integrator's rooms share, below all of them: where a body is
 * along the track, the grade forces on it, the train's brake application
 * and the check that a run is prepared.  It calls nothing of the
 * integrator's own.
 */
#include "integrator_impl.h"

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

void vtbi_grade_forces(const vtb_integrator *it, struct vtbi_car *car, double *f)
{
    for (int i = 0; i < ND; ++i) f[i] = 0.0;
    for (int i = 2; i < ND; i += 3)
        f[i] = car->vp.mass_diag[i] * G_ACC *
               vtb_gradient_at(it->tp.track, vtbi_body_chainage(car, i), &car->vs.hint_grad[i]) /
               1000.0;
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
