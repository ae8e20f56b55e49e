/*
 * The energy account (docs/MODEL.md section 7): the stored energies of the
 * vehicle and the track, and the works of a step as mean force times
 * increment (exact for Newmark's average acceleration on the linear parts).
 * The track's damping, base and creep-on-rail works are summed inside the
 * track's commit (integrator_step.c), in the sweep that updates the rail.
 */
#include <math.h>

#include "integrator_impl.h"
#include "pair.h"

double vtbi_potential_energy(const vtb_integrator *it)
{
    double e = 0.0;
    for (int c = 0; c < it->n_cars; ++c) {
        const struct vtbi_car *car = &it->cars[c];
        /* vertical: z DOFs are 0, 3, 6, 9, 12, 15, 18 */
        for (int i = 0; i < ND; i += 3) e += car->vp.mass_diag[i] * G_ACC * car->vs.q[i];
        /* along the grade: -m g integral of i/1000 dx, per body */
        for (int i = 2; i < ND; i += 3)
            e -= car->vp.mass_diag[i] * G_ACC *
                 vtb_gradient_integral(it->tp.track, vtbi_body_chainage(car, i)) / 1000.0;
    }
    return e;
}

double vtbi_kinetic_energy(const vtb_integrator *it)
{
    double e = 0.0;
    for (int c = 0; c < it->n_cars; ++c) {
        const struct vtbi_car *car = &it->cars[c];
        for (int i = 0; i < ND; ++i)
            e += 0.5 * car->vp.mass_diag[i] * car->vs.qd[i] * car->vs.qd[i];
    }
    if (it->tp.has_track)
        e += 0.5 * vtb_fe_quadratic(&it->tp.fe, it->tp.fe.m, it->ts.ud, it->ts.ud);
    return e;
}

double vtbi_elastic_energy(const vtb_integrator *it)
{
    double e = 0.0;
    for (int c = 0; c < it->n_cars; ++c) {
        const struct vtbi_car *car = &it->cars[c];
        double Kq[ND];
        vtb_matvec(ND, car->vp.K, car->vs.q, Kq);
        for (int i = 0; i < ND; ++i) e += 0.5 * car->vs.q[i] * Kq[i];
    }
    if (it->tp.has_track)
        e += 0.5 * vtb_fe_quadratic(&it->tp.fe, it->tp.fe.k, it->ts.u, it->ts.u);
    /* section 11: the supports' true springs, the thermal strain */
    if (it->tp.has_track && it->rl.active) e += vtbi_rail_elastic_correction(it);
    /* the loaded elements' own bending and stretching under the wheels,
     * 1/2 cz P^2 + 1/2 cx F^2 (vtb_rail_point) */
    if (it->tp.has_track && it->tp.fe.element_bending)
        for (int c = 0; c < it->n_cars; ++c)
            for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
                const struct wheel_state *w = &it->cars[c].vs.w[k];
                e += 0.5 * (w->point->cz * w->P * w->P + w->point->cx * w->F * w->F);
            }
    /* Hertz: the integral of kH y^1.5 dy is 0.4 P y */
    for (int c = 0; c < it->n_cars; ++c)
        for (int k = 0; k < VTB_CAR_WHEELS; ++k)
            e += 0.4 * it->cars[c].vs.w[k].P * it->cars[c].vs.w[k].y;
    for (int k = 0; k < it->n_couplers; ++k)
        e += vtbi_coupler_elastic_energy(&it->couplers[k], it->couplers[k].d);
    return e;
}

double vtbi_energy_residual(const vtb_integrator *it)
{
    const struct vtbi_energy *en = &it->en;
    double r = vtbi_kinetic_energy(it) + vtbi_potential_energy(it) + vtbi_elastic_energy(it) -
               en->initial_total + en->brake + en->suspension_damping + en->track_damping +
               en->creep - en->creep_on_rail - en->profile - en->base + en->plastic -
               en->rail_load;
    if (it->n_couplers > 0) r += vtbi_coupler_dissipation(it->couplers, it->n_couplers);
    if (en->resistance != 0.0) r += en->resistance;
    return r;
}

void vtbi_accumulate_vehicle_energy(vtb_integrator *it, const struct vtbi_step *st)
{
    const double dt = st->dt;
    for (int c = 0; c < it->n_cars; ++c) {
        struct vtbi_car *car = &it->cars[c];
        const struct vtbi_car_step *cs = &it->car_steps[c];
        const double Rw = car->vp.veh[VTB_VEHICLE_RW];
        const double *dq = cs->dq, *qdd_new = cs->qdd_new;
        double vbar[ND], Cv[ND];
        int i = 0;
#if VTB_HAVE_PAIR
        for (; i + 2 <= ND; i += 2)
            vtb_pair_store(vbar + i,
                           0.5 * (vtb_pair_load(car->vs.qd + i) + vtb_pair_load(cs->qd_new + i)));
#endif
        for (; i < ND; ++i) vbar[i] = 0.5 * (car->vs.qd[i] + cs->qd_new[i]);
        if (car->vp.C_grouped) vtb_sparse21_grouped_product(&car->vp.C_group, vbar, Cv);
        else vtb_sparse21_product(&car->vp.C_sparse, vbar, Cv);
        double d = 0.0;
        for (i = 0; i < ND; ++i) d += dq[i] * Cv[i];
        it->en.suspension_damping += d;
        /* the running resistance: the mean of the forces the step's two
         * ends saw, times the car body's travel */
        if (car->resistance != 0.0 || cs->resistance != 0.0) {
            double wr = 0.5 * (car->resistance + cs->resistance) * dq[DOF_XC];
            it->en.resistance += wr;
            car->resistance_work += wr;
        }
        /* the wheels' works, summed wheel by wheel as into the account
         * (the sums in locals: the same additions in the same order) */
        const int rigid = it->law == VTB_CONTACT_RIGID, has_track = it->tp.has_track;
        const int reaction = car->vp.veh[VTB_VEHICLE_BRAKE_REACTION] != 0.0;
        double brake = it->en.brake, creep = it->en.creep, profile = it->en.profile;
        for (int k = 0; k < VTB_CAR_WHEELS; ++k) {
            const struct wheel_state *w = &car->vs.w[k];
            const struct wheel_eval *e = &cs->e[k];
            int gp = DOF_PHI(k), gx = DOF_XW(k);
            double Fbar = 0.5 * (w->F + e->F);
            if (rigid) {
                /* the prescribed motion takes the energy: F on x, Jw phi'' on spin */
                double Qn = car->vp.mass_diag[gp] * car->vs.qdd[gp],
                       Q1 = car->vp.mass_diag[gp] * qdd_new[gp];
                brake += Fbar * dq[gx] - 0.5 * (Qn + Q1) * dq[gp];
            } else {
                double tbar = 0.5 * (w->torque + cs->tau_new[k]);
                double rot = dq[gp];
                if (reaction) rot += dq[DOF_THT(BOGIE_OF_WHEEL(k))];
                brake += tbar * rot;
                double fw = Fbar * (dq[gx] - Rw * dq[gp]);
                creep += fw;
                car->vs.ws[k].frictional_work += fw;
            }
            /* the profile's work: P times the slope of the rail top under
             * the moving wheel (the bent rail's, with half the slope of the
             * loaded element's own deflection cz P, as in rail_slope) */
            double pw_old = w->P * (w->irregularity_slope + w->rail_slope) * car->vs.qd[gx];
            double rail_slope_new = has_track ? cs->rv.slope[k] - 0.5 * cs->rv.dcz[k] * e->P : 0.0;
            double pw_new = e->P * (e->r_slope + rail_slope_new) * cs->qd_new[gx];
            profile += 0.5 * dt * (pw_old + pw_new);
        }
        it->en.brake = brake;
        it->en.creep = creep;
        it->en.profile = profile;
    }
}
